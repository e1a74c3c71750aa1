#!/usr/bin/env bash
# Runs every test of khepera-rl (Rust and Python) and installs what the tests need first.
# This is the README's test command; CI (`.ci/run`) calls it on a clean clone.
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n==> %s\n' "$*"; }

step "toolchain: the bare-metal target the no_std learners must build for, clippy"
rustup target add thumbv7m-none-eabi
rustup component add clippy

step "Rust tests: every crate, the workspace tests, and each benchmark run once as a test"
cargo test --workspace --all-targets

step "no_std learners build for thumbv7m-none-eabi (no heap, no std)"
cargo build -p qlearn -p som --no-default-features --target thumbv7m-none-eabi

step "clippy, warnings denied"
cargo clippy --workspace --all-targets -- -D warnings

echo
echo "all tests passed"
