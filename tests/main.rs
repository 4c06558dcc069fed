//! Whole-system tests.

// The hard-case catalogue (shared/spec/hard-cases.md) as one printed table of figures.
mod hard_cases;

// Running rta in a child process (exit codes, stderr, signals).
mod support;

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
