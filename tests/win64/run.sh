#!/usr/bin/env bash
# The win64 binary under wine against the linux64 binary: the same host (host.c), built
# natively and with mingw-w64, runs the swept sine through each binary of the one .fmu,
# and the two outputs must agree to TOLERANCE rad; with the defaults, and again with every
# feature on (the featured instance of tests/common/featured.rs, column and pinion assist,
# its boost map read from the .fmu's resources through each platform's
# fmuResourceLocation), and in steer-by-wire (featured.rs's preset, the column cut, and the
# clutch closed mid-run). Then the second FMU beside it,
# SingleTrackCar.fmu: the same way loop_host.c runs the study's closed loop of both FMUs,
# each from its own archive (SteeringSystem.dll and SingleTrackCar.dll under wine), and
# every quantity it prints must agree with linux64's to TOLERANCE of its largest value.
#
# usage: tests/win64/run.sh [path/to/SteeringSystem.fmu]   (make test-win64; the car's
# .fmu is taken from beside it)
set -euo pipefail
cd "$(dirname "$0")/../.."
FMU=$(realpath "${1:-target/fmu/SteeringSystem.fmu}")
CAR_FMU=$(dirname "$FMU")/SingleTrackCar.fmu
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

# The binaries, the GUIDs and the value references come from the .fmu files themselves: a
# line of arguments for host.c, and for loop_host.c one for the steering and one for the car.
mkdir -p "$work/win"
python3 - "$FMU" "$CAR_FMU" "$work" >"$work/arguments.txt" <<'PYTHON'
import sys, zipfile, xml.etree.ElementTree as ET
work = sys.argv[3]

def unpack(fmu, model):
    """Writes the model's two binaries and returns a function giving its GUID and value references."""
    with zipfile.ZipFile(fmu) as z:
        for name, out in [(f"binaries/linux64/{model}.so", f"{model}.so"), (f"binaries/win64/{model}.dll", f"win/{model}.dll")]:
            with open(f"{work}/{out}", "wb") as f:
                f.write(z.read(name))
        md = ET.fromstring(z.read("modelDescription.xml"))
    vr = {v.get("name"): v.get("valueReference") for v in md.iter("ScalarVariable")}
    return lambda *names: " ".join([md.get("guid"), *(vr[n] for n in names)])

steering, car = unpack(sys.argv[1], "SteeringSystem"), unpack(sys.argv[2], "SingleTrackCar")

# The featured instance's parameters for host.c's -p (fmi2_host.h: Reals as the bits of the
# doubles), from its one definition, and the .fmu's resources for its boost map.
import os, struct, urllib.parse
sys.path.insert(0, os.path.join(os.getcwd(), "tests", "python"))
from featured import CLUTCHED, by_wire_clutch_time, by_wire_preset, by_wire_start_values, featured_start_values, locations
with zipfile.ZipFile(sys.argv[1]) as z:
    md = ET.fromstring(z.read("modelDescription.xml"))
    z.extractall(f"{work}/fmu", [n for n in z.namelist() if n.startswith("resources/")])
kinds = {v.get("name"): (v.get("valueReference"), next(iter(v)).tag) for v in md.iter("ScalarVariable")}
# The variants (the featured instance's locations, steer-by-wire open and clutched), each
# with its clutch option for host.c ("-" for none), and the resources folder as each
# platform's file: URI (under wine the drive Z: is /), percent-encoded.
resources = urllib.parse.quote(f"{work}/fmu/resources/")
variants = {location: featured_start_values(location) for location in locations()}
variants[by_wire_preset()] = variants[CLUTCHED] = by_wire_start_values()
clutch = {CLUTCHED: f"{kinds['sbw.clutch'][0]},{round(by_wire_clutch_time() / 1e-3)}"}
with open(f"{work}/featured.txt", "w") as names:
    names.write(f"file://{resources} file:///Z:{resources}\n" + " ".join(variants) + "\n"
                + " ".join(clutch.get(v, "-") for v in variants) + "\n")
for location, values in variants.items():
    with open(f"{work}/win/featured-{location}.txt", "w") as f:
        for name, value in values.items():
            vr, kind = kinds[name]
            if kind == "Real":
                f.write(f"r {vr} {struct.unpack('<Q', struct.pack('<d', value))[0]:016x}\n")
            elif kind == "Integer":
                f.write(f"i {vr} {value}\n")
            else:
                assert kind == "String" and os.path.isfile(f"{work}/fmu/resources/{value}"), (name, kind, value)
                f.write(f"s {vr} {value}\n")
print(steering("driver.mode", "driver.steeringWheelAngle", "kingpin.momentLeft", "kingpin.momentRight",
               "wheel.angleLeft", "wheel.angleRight"))
print(steering("driver.steeringWheelAngle", "kingpin.momentLeft", "kingpin.momentRight", "vehicle.speed",
               "wheel.angleLeft", "wheel.angleRight"))
print(car("wheel.angleLeft", "wheel.angleRight", "kingpin.momentLeft", "kingpin.momentRight", "vehicle.speed",
          "vehicle.yawRate", "vehicle.lateralAcceleration"))
PYTHON
{ read -r -a args; read -r -a loop_steering; read -r -a loop_car; } <"$work/arguments.txt"
{ read -r linux_resources win_resources; read -r -a locations; read -r -a clutches; } <"$work/featured.txt"
# host.c's clutch option of each variant (none but the clutched steer-by-wire one's).
declare -A clutch_option
for i in "${!locations[@]}"; do
  [ "${clutches[$i]}" = - ] && clutch_option[${locations[$i]}]="" || clutch_option[${locations[$i]}]="-c ${clutches[$i]}"
done

for host in host loop_host; do
  gcc -std=c99 -O2 -Wall -Wextra -o "$work/$host" "tests/win64/$host.c" -ldl -lm
  x86_64-w64-mingw32-gcc -std=c99 -O2 -Wall -Wextra -o "$work/win/$host.exe" "tests/win64/$host.c"
done
# Rust's std imports ProcessPrng from bcryptprimitives.dll, which Debian's wine 8.0 lacks:
# a shim beside the host .exe (the DLL search starts there), for this test only.
imports=$(x86_64-w64-mingw32-objdump -p "$work/win/SteeringSystem.dll" | grep 'DLL Name:')
if grep -qi 'bcryptprimitives.dll' <<<"$imports"; then
  x86_64-w64-mingw32-gcc -O2 -shared -o "$work/win/bcryptprimitives.dll" tests/win64/bcryptprimitives.c -ladvapi32
  echo "win64 test: SteeringSystem.dll imports bcryptprimitives.dll (ProcessPrng); using the shim"
fi

# Each linux64 run also writes its inputs; the win64 binaries run twice: with the Windows
# host's own inputs (as a Windows master would drive them), and with exactly the linux64
# host's inputs (so that only the binaries differ, not the two hosts' libm).
loop_linux=("$work/SteeringSystem.so" "${loop_steering[@]}" "$work/SingleTrackCar.so" "${loop_car[@]}")
loop_win=(SteeringSystem.dll "${loop_steering[@]}" SingleTrackCar.dll "${loop_car[@]}")
"$work/host" "$work/SteeringSystem.so" "${args[@]}" -w "$work/win/inputs.txt" >"$work/linux64.txt"
"$work/loop_host" "${loop_linux[@]}" -w "$work/win/loop-inputs.txt" >"$work/loop-linux64.txt"
# The featured instance, its assist at each location, and steer-by-wire, each boost map
# relative to the resources folder.
for at in "${locations[@]}"; do
  # shellcheck disable=SC2086 # the clutch option is two words or none
  "$work/host" "$work/SteeringSystem.so" "${args[@]}" -u "$linux_resources" -p "$work/win/featured-$at.txt" ${clutch_option[$at]} \
    -w "$work/win/featured-$at-inputs.txt" >"$work/featured-$at-linux64.txt"
done
# A new prefix first (wineboot; its complaints about the missing 32-bit half go to a log).
timeout 300 wine wineboot --init >"$work/wineboot.log" 2>&1 || { cat "$work/wineboot.log" >&2; exit 1; }
(cd "$work/win" && timeout 300 wine host.exe SteeringSystem.dll "${args[@]}" </dev/null >"$work/win64.txt")
(cd "$work/win" && timeout 300 wine host.exe SteeringSystem.dll "${args[@]}" -r inputs.txt </dev/null >"$work/win64-same-inputs.txt")
(cd "$work/win" && timeout 300 wine loop_host.exe "${loop_win[@]}" </dev/null >"$work/loop-win64.txt")
(cd "$work/win" && timeout 300 wine loop_host.exe "${loop_win[@]}" -r loop-inputs.txt </dev/null >"$work/loop-win64-same-inputs.txt")
for at in "${locations[@]}"; do
  # shellcheck disable=SC2206 # the clutch option is two words or none
  featured_win=(-u "$win_resources" -p "featured-$at.txt" ${clutch_option[$at]})
  (cd "$work/win" && timeout 300 wine host.exe SteeringSystem.dll "${args[@]}" "${featured_win[@]}" </dev/null >"$work/featured-$at-win64.txt")
  (cd "$work/win" && timeout 300 wine host.exe SteeringSystem.dll "${args[@]}" "${featured_win[@]}" -r "featured-$at-inputs.txt" \
    </dev/null >"$work/featured-$at-win64-same-inputs.txt")
done

python3 - "$work" "$TOLERANCE" "${locations[@]}" <<'PYTHON'
import math, sys
work, tolerance, locations = sys.argv[1], float(sys.argv[2]), sys.argv[3:]
read = lambda name: [[float(x) for x in line.split()] for line in open(f"{work}/{name}") if line.strip()]

def compare(test, prefix, columns, checked, relative):
    """Both win64 runs against linux64: each column's differences, and the worst of the columns
    from `checked` on, absolute (rad) or relative to each column's largest value, against the
    tolerance."""
    linux = read(f"{prefix}linux64.txt")
    unit = "of each quantity's largest value" if relative else "rad"
    ok = True
    for name, label in [(f"{prefix}win64.txt", "own inputs"), (f"{prefix}win64-same-inputs.txt", "linux64's inputs")]:
        win = read(name)
        assert len(linux) == len(win) == 1001, f"{len(linux)} linux64 lines, {len(win)} win64 lines ({label}); expected 1001 each"
        worst, unequal, count = 0.0, 0, 0
        for i, column in enumerate(columns):
            d = [abs(a[i] - b[i]) if math.isfinite(a[i]) and math.isfinite(b[i]) else math.inf for a, b in zip(linux, win)]
            print(f"{test} ({label}): {column:27s} {len(d)} values, {sum(x != 0 for x in d)} differ, largest difference {max(d):.3g}")
            if i >= checked:
                scale = max(abs(r[i]) for r in linux) if relative else 1.0
                worst, unequal, count = max(worst, max(d) / scale), unequal + sum(x != 0 for x in d), count + len(d)
        largest = ", ".join(f"{max(abs(r[i]) for r in linux):.4g}" for i in range(checked, len(columns)))
        print(f"{test} ({label}): {', '.join(columns[checked:])}, win64 under wine against linux64: {count} values, "
              f"{unequal} not bit-equal, largest difference {worst:.3g} {unit} (tolerance {tolerance:g}; largest values {largest})")
        ok = ok and worst <= tolerance
    return ok

steering = compare("win64 test", "", ["time", "steering-wheel angle", "its rate", "wheel.angleLeft", "wheel.angleRight"], 3, False)
featured = all([compare(f"win64 featured test, {at}", f"featured-{at}-", ["time", "steering-wheel angle", "its rate",
                                                                                 "wheel.angleLeft", "wheel.angleRight"], 3, False)
                for at in locations])
loop = compare("win64 loop test", "loop-", ["time", "wheel.angleLeft", "wheel.angleRight", "vehicle.yawRate",
                                           "vehicle.lateralAcceleration", "kingpin.momentLeft"], 1, True)
sys.exit(0 if steering and featured and loop else 1)
PYTHON
