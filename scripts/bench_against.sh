#!/usr/bin/env bash
# Times fmi2DoStep of this checkout's FMU against another revision's, in one run: builds
# REV in a throw-away worktree, then runs the native bench (benches/do_step.rs) on both
# FMUs in turn, ROUNDS times, so both see the same machine load. Ratios are what count;
# these machines are shared and noisy.
#   scripts/bench_against.sh REV [ROUNDS]
set -euo pipefail
cd "$(dirname "$0")/.."
rev=${1:?usage: scripts/bench_against.sh REV [ROUNDS]}
rounds=${2:-3}
other=$(mktemp -d)
trap 'git worktree remove --force "$other" >/dev/null 2>&1 || true' EXIT
git worktree add --detach -q "$other" "$rev"
echo "building $rev in $other"
(cd "$other" && cargo build --release -q 2>/dev/null)
cargo build --release -q 2>/dev/null
cargo bench --bench do_step --no-run -q 2>/dev/null
for k in $(seq "$rounds"); do
  echo "--- round $k: $rev"
  STEERING_BENCH_TARGET="$other/target" cargo bench -q --bench do_step 2>/dev/null | grep -E "FMU:|ns per"
  echo "--- round $k: this checkout"
  cargo bench -q --bench do_step 2>/dev/null | grep -E "FMU:|ns per"
done
