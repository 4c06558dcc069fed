//! # rta's whole-system tests
//!
//! One test binary; each module below is one topic, roughly in the order a reader meets
//! the system. Unit tests of single functions live beside the code in each crate.
//!
//! Run everything with `cargo test --release`; one topic with
//! `cargo test --release -p rta-tests -- closed_form`.

// Running the `rta` command, scratch directories, reading images back.
mod support;

// A diffuse sphere under one lamp: every pixel equals cos θ / d² · I · C (thesis §4.3.9).
mod closed_form;

// Area lights, spots and emissive surfaces against closed forms (irradiance, cone edge).
mod lights;

// The `.rta` format: every field, and the exact `path:line:col` message for a bad value.
mod rta_format;

// `rta render` and `rta check` as a user runs them: outputs, determinism, stats, errors.
mod render_cli;

// `rta render`'s output: checked first, `-` for stdin/stdout, 16-bit, alpha, EXR attributes, HDR.
mod output;

// rta diff against rta compare, check's warnings and --json, -q, -v, short flags.
mod conventions;

// `rta convert`: whole or refused with the list; mesh references rebased.
mod convert;

// The camera kinds: orthographic, panorama and fisheye against their closed forms, their
// keys' refusals word for word, threads and splits, conversion, keyframes, twins, glTF.
mod cameras;

// `rta inspect` and `--aov`: the inspected pixel is the rendered one, terms and layers sum to it.
mod inspect;

// The invariants written in ARCHITECTURE.md that a test can check.
mod architecture;

// The hard-case catalogue (tests/HARD_CASES.md) as one printed table of figures.
mod hard_cases;

// Malformed files under tests/data/bad give path:line:col and exit 2; resource limits.
mod bad_input;

// SIGINT/SIGTERM mid-render, --resume, and bytes equal to an uninterrupted render.
mod interrupt_resume;

// Same scene + seed gives the same bytes for every registered model and thread count.
mod determinism;

// Translated/scaled scenes, contact shadows, a hall of mirrors at depth 256.
mod robustness;

// proptest: hit points on the surface within the bound; spawned rays never re-hit.
mod intersection_props;

// The fuzz corpus, the bad files and fuzz crashes through the fuzzers' entry points.
mod fuzz_regressions;
// --max-objects in the TOML, OBJ and glTF loaders (triangles and node instances count).
mod object_limits;

// RTA2, the display layer: screens and palettes in indexed PNGs, dithering, the window
// under Xvfb, the terminal's ANSI text, the example display outside rta2, rta2 ⊥ rta1.
mod display;

// The display boundary in motion: stop and abort, tick, a failing display dropped, the
// palette from the first block, Sixel decoded back, the web page, --progressive.
mod display_flow;

// The illumination-model catalogue: every model renders, Hall's adaptive depth, example 07.
mod models;

// Hard cases T1–T6 and B1–B2: watertight triangles, re-intersection, degenerate and
// coplanar triangles, a far mesh, the BVH against the brute-force loop, and packets of rays
// against single rays.
mod hard_cases_mesh;

// Cone tracing's coverage against supersampling: edges, horizon, penumbra, two occluders.
mod cone;

// Hard cases V1–V3: cone tracing's coverage at tangency, on the horizon, of a thin cylinder.
mod hard_cases_cone;
// OBJ/MTL and glTF loading, automatic framing, flat/Gouraud/Phong shading.
mod meshes;
// The files a scene reads (confinement, FIFOs, scene-wide limits, MTL, includes, quoting)
// and the checkpoint rules.
mod scene_files;
// The TOML scene format: .rta twins, exact error messages, settings and flags.
mod scene_formats;

// Material parameters reach the models: each used key changes the image as it means,
// each ignored one is warned about (`--strict`: refused); the key × model table.
mod material_params;

// The physically based reference and distributed ray tracing against closed forms.
mod pathtrace;

// `rta compare`: speed against error, the files it writes and its input errors.
mod compare;

// `rta export --to povray`: every scene's POV-Ray twin renders (the mesh scene's mesh2 with
// normals) through the same camera, a sphere and the bunny where rta sees them, and the
// orthographic, panorama and fisheye cameras as POV-Ray's orthographic, spherical, fisheye.
mod povray_twins;

// `rta export --to mitsuba`: a mesh file's twin carries its triangles in a PLY side file.
mod mitsuba_twins;

// The walkthrough (rta/src/book): its programs run, exercise solutions, en/es parity.
mod book;

// Beyond one machine: --tile/--crop parts stitched to the bits of one render, the
// stitcher's refusals word for word, animation frames alone and in a sequence.
mod split;

// --aa adaptive: split and thread invariance, a disc edge's coverage, exact sample counts, bad flags.
mod aa;

// Shell completions and manual pages, generated from the command line.
mod shell;

// Radiosity (thesis §3.7.5): form factors against closed forms, a closed cube's row
// sums and reciprocity, the furnace under three solvers, thread invariance.
mod radiosity;

// Solid textures: Perlin's noise against its reference value, hard case X1.
mod textures;
