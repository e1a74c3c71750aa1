//! Experiments of khepera-rl, shared by the CLI and the Python binding.
#![warn(missing_docs)]
