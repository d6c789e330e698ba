#!/usr/bin/env bash
# Installs what a fresh Debian/Ubuntu machine with Rust lacks, and nothing twice:
#   - libclang-dev: bindgen in the fmi-sys crate needs it;
#   - valgrind: the memory check of the FMU binary (scripts/memcheck.sh);
#   - python3-venv, where the system Python keeps venv apart;
#   - .venv with the Python packages pinned in requirements.txt (fmpy, numpy, scipy,
#     matplotlib, dask and distributed, pytest).
set -euo pipefail
cd "$(dirname "$0")/.."

need=()
dpkg -s libclang-dev >/dev/null 2>&1 || need+=(libclang-dev)
command -v valgrind >/dev/null 2>&1 || need+=(valgrind)
python3 -c 'import ensurepip, venv' >/dev/null 2>&1 || need+=(python3-venv)
if ((${#need[@]})); then
  sudo=""
  [ "$(id -u)" -ne 0 ] && sudo=sudo
  echo "setup: installing ${need[*]} with apt-get"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${need[@]}" >/dev/null
fi

if [ ! -x .venv/bin/python ] || ! cmp -s requirements.txt .venv/requirements.installed; then
  echo "setup: creating .venv with the pinned Python packages"
  python3 -m venv .venv
  .venv/bin/pip install -q --disable-pip-version-check -r requirements.txt
  cp requirements.txt .venv/requirements.installed
fi
