#!/usr/bin/env bash
# Instructions per communication step, counted by callgrind on examples/step_driver.rs:
# each loop (step, get, featured, by-wire, all; see the example) is run for two numbers of steps,
# and the difference of the totals over the difference of the steps is what one step
# costs, set-up and loading cancelled. Deterministic, so unlike the timings it is not
# disturbed by the load of a shared machine.
#   scripts/instructions.sh [TARGET_DIR]   (default: this checkout's target/)
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 1 ] && export STEERING_BENCH_TARGET=$1
cargo build --release -q --example step_driver 2>/dev/null
driver=target/release/examples/step_driver
short=2000
long=12000
total() {
  valgrind --tool=callgrind --callgrind-out-file=/dev/null "$driver" "$1" "$2" 2>&1 | sed -n 's/.*Collected : *\([0-9]*\).*/\1/p'
}
for loop in step get featured by-wire all; do
  a=$(total "$loop" "$short")
  b=$(total "$loop" "$long")
  echo "$loop: $(( (b - a) / (long - short) )) instructions per step"
done
