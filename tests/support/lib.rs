//! Shared helpers for the workspace-level integration tests and benchmarks.

mod large_arena;

pub use large_arena::large_arena_toml;
