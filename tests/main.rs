//! Whole-system tests.

// Hard cases T1–T6 and B1–B2: watertight triangles, re-intersection, degenerate and
// coplanar triangles, a far mesh, and the BVH against the brute-force loop.
mod hard_cases_mesh;
// OBJ/MTL and glTF loading, automatic framing, flat/Gouraud/Phong shading.
mod meshes;
// The TOML scene format: .rta twins, exact error messages, settings and flags.
mod scene_formats;
