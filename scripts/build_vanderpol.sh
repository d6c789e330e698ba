#!/usr/bin/env bash
# Builds the Reference FMU VanDerPol (FMI 2.0, linux64) from a Reference-FMUs source checkout
# into target/bench/VanDerPol.fmu, the yardstick issue 11 names for the cost through fmpy:
#   git clone https://github.com/modelica/Reference-FMUs /tmp/Reference-FMUs
#   scripts/build_vanderpol.sh /tmp/Reference-FMUs
#   .venv/bin/python scripts/bench_fmpy.py --yardstick target/bench/VanDerPol.fmu
set -euo pipefail
src=$(cd "${1:?usage: scripts/build_vanderpol.sh REFERENCE_FMUS_DIR}" && pwd)
cd "$(dirname "$0")/.."
out=target/bench/vanderpol
rm -rf "$out" && mkdir -p "$out/fmu/binaries/linux64"
gcc -O2 -shared -fPIC -DFMI_VERSION=2 -DDISABLE_PREFIX -I"$src/include" -I"$src/VanDerPol" \
  "$src/src/fmi2Functions.c" "$src/src/cosimulation.c" "$src/VanDerPol/model.c" \
  -o "$out/fmu/binaries/linux64/VanDerPol.so"
cp "$src/VanDerPol/FMI2.xml" "$out/fmu/modelDescription.xml"
rm -f target/bench/VanDerPol.fmu
(cd "$out/fmu" && zip -qr ../../VanDerPol.fmu .)
echo "built target/bench/VanDerPol.fmu"
