#!/usr/bin/env bash
# The win64 binary under wine against the linux64 binary: the same host (host.c), built
# natively and with mingw-w64, runs the swept sine through each binary of the one .fmu,
# and the two outputs must agree to TOLERANCE rad.
#
# usage: tests/win64/run.sh [path/to/SteeringSystem.fmu]   (make test-win64)
set -euo pipefail
cd "$(dirname "$0")/../.."
FMU=$(realpath "${1:-target/fmu/SteeringSystem.fmu}")
# Same Rust code, same IEEE-754 arithmetic; what may differ is libm: the DLL's sin, cos and
# atan2 come from msvcrt (wine's own implementation), the .so's from glibc, both within an
# ulp or so but not always the same ulp. A 1-ulp difference (about 1e-17 rad at these
# angles) carried through 10,000 steps of a damped, stable loop stays many orders below
# 1e-12 rad, while any real fault (a wrong value reference, calling convention or struct
# layout, a different build) shows at 1e-6 rad or more.
TOLERANCE=1e-12

for tool in x86_64-w64-mingw32-gcc x86_64-w64-mingw32-objdump wine gcc python3; do
  command -v "$tool" >/dev/null || { echo "win64 test: $tool is missing; run scripts/setup.sh" >&2; exit 1; }
done

work=$(mktemp -d)
export WINEPREFIX="$work/prefix" WINEDEBUG=-all WINEDLLOVERRIDES="mscoree,mshtml=" # no Mono or Gecko prompt
unset DISPLAY WAYLAND_DISPLAY # a console program: no window, and nothing waits for an X server
cleanup() {
  wineserver -k 2>/dev/null || true # this prefix's server only
  rm -rf "$work"
}
trap cleanup EXIT

# The binaries, the GUID and the value references come from the .fmu itself.
mkdir -p "$work/win"
ids=$(python3 - "$FMU" "$work" <<'EOF'
import sys, zipfile, xml.etree.ElementTree as ET
fmu, work = sys.argv[1:]
with zipfile.ZipFile(fmu) as z:
    for name, out in [("binaries/linux64/SteeringSystem.so", "SteeringSystem.so"),
                      ("binaries/win64/SteeringSystem.dll", "win/SteeringSystem.dll")]:
        with open(f"{work}/{out}", "wb") as f:
            f.write(z.read(name))
    md = ET.fromstring(z.read("modelDescription.xml"))
vr = {v.get("name"): v.get("valueReference") for v in md.iter("ScalarVariable")}
names = ["driver.mode", "driver.steeringWheelAngle", "kingpin.momentLeft", "kingpin.momentRight",
         "wheel.angleLeft", "wheel.angleRight"]
print(md.get("guid"), *(vr[n] for n in names))
EOF
)
read -r -a args <<<"$ids"

gcc -std=c99 -O2 -Wall -Wextra -o "$work/host" tests/win64/host.c -ldl -lm
x86_64-w64-mingw32-gcc -std=c99 -O2 -Wall -Wextra -o "$work/win/host.exe" tests/win64/host.c
# Rust's std imports ProcessPrng from bcryptprimitives.dll, which Debian's wine 8.0 lacks:
# a shim beside the host .exe (the DLL search starts there), for this test only.
imports=$(x86_64-w64-mingw32-objdump -p "$work/win/SteeringSystem.dll" | grep 'DLL Name:')
if grep -qi 'bcryptprimitives.dll' <<<"$imports"; then
  x86_64-w64-mingw32-gcc -O2 -shared -o "$work/win/bcryptprimitives.dll" tests/win64/bcryptprimitives.c -ladvapi32
  echo "win64 test: SteeringSystem.dll imports bcryptprimitives.dll (ProcessPrng); using the shim"
fi

# The linux64 run also writes its inputs; the win64 binary runs twice: with the Windows
# host's own inputs (as a Windows master would drive it), and with exactly the linux64
# host's inputs (so that only the binaries differ, not the two hosts' libm).
"$work/host" "$work/SteeringSystem.so" "${args[@]}" -w "$work/win/inputs.txt" >"$work/linux64.txt"
# A new prefix first (wineboot; its complaints about the missing 32-bit half go to a log).
timeout 300 wine wineboot --init >"$work/wineboot.log" 2>&1 || { cat "$work/wineboot.log" >&2; exit 1; }
(cd "$work/win" && timeout 300 wine host.exe SteeringSystem.dll "${args[@]}" </dev/null >"$work/win64.txt")
(cd "$work/win" && timeout 300 wine host.exe SteeringSystem.dll "${args[@]}" -r inputs.txt </dev/null >"$work/win64-same-inputs.txt")

python3 - "$work" "$TOLERANCE" <<'EOF'
import math, sys
work, tolerance = sys.argv[1], float(sys.argv[2])
read = lambda name: [[float(x) for x in line.split()] for line in open(f"{work}/{name}") if line.strip()]
linux = read("linux64.txt")
columns = ["time", "steering-wheel angle", "its rate", "wheel.angleLeft", "wheel.angleRight"]
ok = True
for name, label in [("win64.txt", "own inputs"), ("win64-same-inputs.txt", "linux64's inputs")]:
    win = read(name)
    assert len(linux) == len(win) == 1001, f"{len(linux)} linux64 lines, {len(win)} win64 lines ({label}); expected 1001 each"
    worst, unequal, count = 0.0, 0, 0
    for i, column in enumerate(columns):
        d = [abs(a[i] - b[i]) if math.isfinite(a[i]) and math.isfinite(b[i]) else math.inf for a, b in zip(linux, win)]
        print(f"win64 test ({label}): {column:22s} {len(d)} values, {sum(x != 0 for x in d)} differ, largest difference {max(d):.3g}")
        if i >= 3:
            worst, unequal, count = max(worst, max(d)), unequal + sum(x != 0 for x in d), count + len(d)
    print(f"win64 test ({label}): wheel angles, win64 under wine against linux64: {count} values, {unequal} not bit-equal, "
          f"largest difference {worst:.3g} rad (tolerance {tolerance:g}; largest angle "
          f"{max(abs(r[j]) for r in linux for j in (3, 4)):.4f} rad)")
    ok = ok and worst <= tolerance
sys.exit(0 if ok else 1)
EOF
