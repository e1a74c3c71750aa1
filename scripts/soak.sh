#!/usr/bin/env bash
# Soak run (not part of the test suite): ten million control steps with a learning Q-KOHON in
# a4, checking for NaN, panics and memory growth; prints the peak resident set size.
# SOAK_STEPS overrides the step count.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo test --release --test soak -- --ignored --nocapture
