#!/usr/bin/env bash
# Wall time of the full sweep (what `make sweep` runs, 18 x 18 at 10 deg) from an empty cache,
# another revision's harness against this checkout's, in turn, ROUNDS times, so both see the
# same machine load; then every index of the two results.json compared. Both use this
# checkout's FMU (target/fmu/SteeringSystem.fmu, build it first) and .venv. Ratios are what
# count: these machines are shared and noisy.
#   scripts/sweep_against.sh REV [ROUNDS]
set -euo pipefail
cd "$(dirname "$0")/.."
rev=${1:?usage: scripts/sweep_against.sh REV [ROUNDS]}
rounds=${2:-1}
fmu=target/fmu/SteeringSystem.fmu
[ -f "$fmu" ] || { echo "$fmu is missing: run cargo build --release first" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/other"
git archive "$rev" harness/src | tar -x -C "$work/other"
python=.venv/bin/python

run() {  # run LABEL SRC OUT: one sweep, its wall and CPU time on one line
  local label=$1 src=$2 out=$3
  rm -rf "$out"
  /usr/bin/time -f "%e %U %S" -o "$work/time" env PYTHONPATH="$src" "$python" -m steering_harness sweep --step 10 \
    --fmu "$fmu" --out "$out" >/dev/null 2>"$work/log" || { tail -5 "$work/log" >&2; exit 1; }
  read -r wall user sys <"$work/time"
  printf '%-24s wall %7.1f s   CPU %7.1f s (user %.1f, sys %.1f)   load %s\n' "$label" "$wall" \
    "$(echo "$user + $sys" | bc)" "$user" "$sys" "$(cut -d' ' -f1 /proc/loadavg)"
}

for k in $(seq "$rounds"); do
  echo "--- round $k"
  run "$rev" "$work/other/harness/src" "$work/out-other"
  run "this checkout" harness/src "$work/out-this"
done

"$python" - "$work/out-other/results.json" "$work/out-this/results.json" <<'EOF'
import json, math, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
rows_a = {(r["phase_angle"], r["initial_angle"]): r["indices"] for r in a["points"]}
rows_b = {(r["phase_angle"], r["initial_angle"]): r["indices"] for r in b["points"]}
assert rows_a.keys() == rows_b.keys(), "the two sweeps ran different designs"
worst, differing, total = {}, 0, 0
for key, values in rows_a.items():
    for name, v in values.items():
        w = rows_b[key][name]
        total += 1
        if v is None or w is None or (isinstance(v, float) and math.isnan(v)):
            same = (v is None) == (w is None)
        else:
            same = v == w
            if not same:
                change = abs(w - v) / abs(v) if v != 0 else abs(w - v)
                worst[name] = max(worst.get(name, 0.0), change)
        differing += not same
print(f"indices: {total - differing} of {total} values identical over {len(rows_a)} designs")
for name, change in sorted(worst.items(), key=lambda kv: -kv[1]):
    print(f"  {name:60s} largest relative change {change:.3g}")
EOF
