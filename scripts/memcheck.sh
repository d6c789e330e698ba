#!/usr/bin/env bash
# The call-sequence fuzzers (FMI 2.0: tests/fuzz_calls.rs, FMI 3.0: tests/fuzz_calls3.rs) and
# their instantiate/free cycles under valgrind memcheck: passes only with zero memory errors
# and zero bytes definitely or indirectly lost, for each.
# FUZZ_CALLS sets the fuzzers' calls under valgrind (default 100,000 each; natively the
# tests make 1,000,000), FREE_CYCLES the cycles (default 10,000 each).
set -euo pipefail
cd "$(dirname "$0")/.."
command -v valgrind >/dev/null || { echo "memcheck: valgrind is not installed (scripts/setup.sh installs it)"; exit 1; }
# One cargo call builds both test binaries.
binaries=$(cargo test --test fuzz_calls --test fuzz_calls3 --no-run --message-format=json 2>/dev/null \
  | python3 -c 'import json, sys
for line in sys.stdin:
    m = json.loads(line)
    if m.get("reason") == "compiler-artifact" and m.get("executable") and m["target"]["name"] in ("fuzz_calls", "fuzz_calls3"):
        print(m["target"]["name"], m["executable"])')
failed=0
total_start=$(date +%s)
while read -r name binary; do
  log=$(mktemp)
  status=0
  start=$(date +%s)
  FUZZ_CALLS=${FUZZ_CALLS:-100000} FREE_CYCLES=${FREE_CYCLES:-10000} valgrind --tool=memcheck --error-exitcode=99 \
    --leak-check=full --show-leak-kinds=definite,indirect --errors-for-leak-kinds=definite,indirect \
    "$binary" --test-threads=1 --nocapture >"$log" 2>&1 || status=$?
  echo "memcheck: $name ($(( $(date +%s) - start )) s under valgrind)"
  grep -oE "fuzzer3?: .*|test result.*" "$log" || true
  grep -E "ERROR SUMMARY|definitely lost|indirectly lost|All heap blocks were freed" "$log" | sed 's/^==[0-9]*== /memcheck: /'
  if [ "$status" -ne 0 ]; then
    echo "memcheck: $name FAILED (exit $status); the full report follows"
    cat "$log"
    failed=1
  fi
  rm -f "$log"
done <<<"$binaries"
[ "$(wc -l <<<"$binaries")" -eq 2 ] || { echo "memcheck: expected the two fuzzer binaries, got: $binaries"; exit 1; }
echo "memcheck: $(( $(date +%s) - total_start )) s in all"
exit "$failed"
