#!/usr/bin/env bash
# Runs every test of khepera-rl (Rust and Python) and installs what the tests need first.
# This is the README's test command; CI (`.ci/run`) calls it on a clean clone.
set -euo pipefail
cd "$(dirname "$0")/.."
# A clean clone gains nothing from incremental compilation, and its caches would double the
# disk the build takes.
export CARGO_INCREMENTAL=0

step() { printf '\n==> %s\n' "$*"; }

step "toolchain: rust-toolchain.toml's, with clippy, rustfmt and the bare-metal target"
rustup toolchain install

step "formatting"
cargo fmt --all --check

step "clippy, warnings denied"
# Clippy checks the dependencies without code generation: those artifacts are its own (and
# cargo doc's below), never the test build's.
cargo clippy --workspace --all-targets -- -D warnings

step "API documentation, warnings denied"
RUSTDOCFLAGS=-Dwarnings cargo doc --no-deps --workspace

step "Rust tests: every crate, the workspace tests, and each benchmark run once as a test"
# The default members: everything but crates/py, whose tests are the Python suite below.
cargo test --all-targets

step "one build: the main job's binary is the one the tests built"
# The feature pins (crates/khepera-sim/Cargo.toml, crates/cli/Cargo.toml) make `cargo run -p cli`
# (README's main job) resolve every crate as `cargo test` does; if they drift, a fresh machine
# compiles the workspace twice.
cli_build=$(cargo build -p cli 2>&1)
printf '%s\n' "$cli_build"
if grep -q '^ *Compiling ' <<<"$cli_build"; then
    echo "cargo build -p cli compiled crates that cargo test had built: a feature pin drifted" >&2
    exit 1
fi

step "no_std learners build for thumbv7m-none-eabi (no heap, no std)"
cargo build -p qlearn -p som --no-default-features --target thumbv7m-none-eabi

step "Python: the khepera_rl package (crates/py): venv, wheel, stubs, pytest"
# Everything Python needs goes into a venv under target/, made here on a clean machine.
py_venv=target/py-venv
if [ ! -x "$py_venv/bin/python" ]; then
    "${PYTHON:-python3}" -m venv "$py_venv"
fi
py="$py_venv/bin/python"
"$py" -m pip install --quiet --disable-pip-version-check -r crates/py/requirements-test.txt
# One build of the extension, in the dev profile: every dependency at opt-level 3 (the root
# manifest). The workspace, rapier and their dependencies resolve as in `cargo test` above
# (the feature pins), so their artifacts are reused.
rm -rf target/py-wheels
"$py_venv/bin/maturin" build --profile dev --manifest-path crates/py/Cargo.toml \
    --out target/py-wheels 2>&1 | tee target/maturin-build.log
# Only the binding's own crates may compile here (pyo3, numpy, ...); the workspace and rapier
# were built by `cargo test` (crates/py/Cargo.toml's and khepera-sim's feature pins).
if grep -E '^ *Compiling (rapier2d|khepera-sim|khepera-lab|serde) ' target/maturin-build.log; then
    echo "the wheel's build compiled crates that cargo test had built: a feature pin drifted" >&2
    exit 1
fi
"$py" -m pip install --quiet --disable-pip-version-check --force-reinstall --no-deps \
    target/py-wheels/khepera_rl-*.whl
# The stubs of the native module against the built module, and the package's own types.
(cd crates/py && "../../$py" -m mypy.stubtest khepera_rl._core)
"$py" -m mypy --strict --no-incremental crates/py/python/khepera_rl
# From crates/py, so that the installed wheel (not the source tree) is what the tests import.
py_status=0
(cd crates/py && "../../$py" -m pytest -q -p no:cacheprovider tests) || py_status=$?
if [ "$py_status" -eq 5 ]; then
    echo "pytest collected no tests in crates/py/tests: the Python suite is missing" >&2
    exit 1
elif [ "$py_status" -ne 0 ]; then
    exit "$py_status"
fi

# --- Recording (crates/record): a `khepera run --mcap` file read by the official mcap reader ---
step "Python: MCAP recordings read by the official mcap reader (tests/python/test_mcap.py)"
# `cargo test` above built the binary its integration tests run; rebuilding it alone would
# resolve other features and recompile half the dependency tree.
test -x target/debug/khepera || { echo "target/debug/khepera is missing: cargo test did not build it" >&2; exit 1; }
mcap_status=0
KHEPERA_BIN="$PWD/target/debug/khepera" "$py" -m pytest -q -p no:cacheprovider tests/python/test_mcap.py \
    || mcap_status=$?
if [ "$mcap_status" -ne 0 ]; then
    echo "tests/python/test_mcap.py failed (pytest status $mcap_status)" >&2
    exit 1
fi
# --- end of Recording ---

# --- Notebook (examples/tour.ipynb): the course notebook executed top to bottom ---
step "Python: examples/tour.ipynb executed top to bottom (tests/python/test_tour.py, nbclient)"
tour_status=0
"$py" -m pytest -q -p no:cacheprovider tests/python/test_tour.py || tour_status=$?
if [ "$tour_status" -ne 0 ]; then
    echo "tests/python/test_tour.py failed (pytest status $tour_status)" >&2
    exit 1
fi
# --- end of Notebook ---

echo
echo "all tests passed"
