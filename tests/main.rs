//! Whole-system tests.

// The hard-case catalogue (shared/spec/hard-cases.md) as one printed table of figures.
mod hard_cases;
