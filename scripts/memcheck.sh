#!/usr/bin/env bash
# The call-sequence fuzzer and 10,000 instantiate/free cycles under valgrind memcheck:
# passes only with zero memory errors and zero bytes definitely or indirectly lost.
# FUZZ_CALLS sets the fuzzer's calls under valgrind (default 100,000; natively the test
# makes 1,000,000).
set -euo pipefail
cd "$(dirname "$0")/.."
command -v valgrind >/dev/null || { echo "memcheck: valgrind is not installed (scripts/setup.sh installs it)"; exit 1; }
binary=$(cargo test --test fuzz_calls --no-run --message-format=json 2>/dev/null \
  | python3 -c 'import json, sys
for line in sys.stdin:
    m = json.loads(line)
    if m.get("reason") == "compiler-artifact" and m.get("executable") and m["target"]["name"] == "fuzz_calls":
        print(m["executable"])')
log=$(mktemp)
status=0
FUZZ_CALLS=${FUZZ_CALLS:-100000} FREE_CYCLES=10000 valgrind --tool=memcheck --error-exitcode=99 \
  --leak-check=full --show-leak-kinds=definite,indirect --errors-for-leak-kinds=definite,indirect \
  "$binary" --test-threads=1 --nocapture >"$log" 2>&1 || status=$?
grep -oE "fuzzer: .*|test result.*" "$log" || true
grep -E "ERROR SUMMARY|definitely lost|indirectly lost|All heap blocks were freed" "$log" | sed 's/^==[0-9]*== /memcheck: /'
if [ "$status" -ne 0 ]; then
  echo "memcheck: FAILED (exit $status); the full report follows"
  cat "$log"
  exit 1
fi
rm -f "$log"
