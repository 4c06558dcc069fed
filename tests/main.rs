//! Whole-system tests.

// The hard-case catalogue (shared/spec/hard-cases.md) as one printed table of figures.
mod hard_cases;

// Running rta in a child process (exit codes, stderr, signals).
mod support;

// Malformed files under tests/data/bad give path:line:col and exit 2; resource limits.
mod bad_input;

// SIGINT/SIGTERM mid-render, --resume, and bytes equal to an uninterrupted render.
mod interrupt_resume;
