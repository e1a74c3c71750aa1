#!/usr/bin/env bash
# The embedded budget of every learner (docs/EMBEDDED.md): state size (size_of), release code
# size for thumbv7m-none-eabi, and host instructions per decision and per update (callgrind).
# Needs the thumbv7m-none-eabi target, llvm-size (or any size that reads ARM ELF) and valgrind.
# Usage: scripts/embedded-budget.sh [LEARNER...]   (default: every learner)
set -euo pipefail
cd "$(dirname "$0")/../tests/support/embedded"
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$(pwd)/../../../target/embedded-budget}"
SIZE="${SIZE:-llvm-size}"
LEARNERS=(qtable hamming1 hamming2 cluster dyna qcon mlp som som_qvec)
if [ $# -gt 0 ]; then LEARNERS=("$@"); fi
N1=1000
N2=3000

cargo build --quiet --release --features host --bin host
host="$CARGO_TARGET_DIR/release/host"
declare -A state
while read -r name bytes; do state[$name]=$bytes; done < <("$host" sizes)

# Instructions (callgrind's Ir) of `host LEARNER MODE N`.
ir() {
  valgrind --tool=callgrind --callgrind-out-file=/dev/null "$host" "$1" "$2" "$3" 2>&1 \
    | sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
}

printf '%-9s %11s %9s %11s %10s %10s\n' learner state_bytes fits_32K thumb_bytes ir_decide ir_update
for l in "${LEARNERS[@]}"; do
  cargo build --quiet --release --target thumbv7m-none-eabi --features "thumb,$l" --bin thumb
  code=$("$SIZE" -A "$CARGO_TARGET_DIR/thumbv7m-none-eabi/release/thumb" \
    | awk '$1 == ".text" || $1 == ".rodata" || $1 == ".ARM.exidx" { s += $2 } END { print s }')
  # The difference between N2 and N1 moves cancels start-up and construction.
  a1=$(ir "$l" act $N1); a2=$(ir "$l" act $N2)
  s1=$(ir "$l" step $N1); s2=$(ir "$l" step $N2)
  decide=$(( (a2 - a1) / (N2 - N1) ))
  update=$(( (s2 - s1) / (N2 - N1) - decide ))
  fits=yes; [ "${state[$l]}" -le 32768 ] || fits=NO
  printf '%-9s %11s %9s %11s %10s %10s\n' "$l" "${state[$l]}" "$fits" "$code" "$decide" "$update"
done
