#!/usr/bin/env bash
# Installs the Debian/Ubuntu packages fracpp builds against, only those that are missing.
# Uses sudo when not run as root. Safe to run again: with everything present it does nothing.
# With --clang it also installs clang, its sanitizer and libFuzzer runtimes and llvm-symbolizer
# (`make sanitize`, `make fuzz`).
set -euo pipefail

packages=(build-essential pkg-config ccache libeigen3-dev libsundials-dev libnlopt-cxx-dev libgtest-dev
          libbenchmark-dev
          gcc-avr avr-libc binutils-avr simavr    # the ATmega328P firmware and its simulated self-test
          libsimavr-dev libelf-dev)               # the firmware-in-the-loop harness (fracpp-peltier-hil)
if [ "${1:-}" = "--clang" ]; then
  packages+=(clang libclang-rt-dev libomp-dev llvm)   # libomp: SUNDIALS's CMake config asks for OpenMP
fi
# Python itself: a machine whose python3 already has venv, ensurepip and headers needs no more.
if ! command -v python3 >/dev/null 2>&1 ||
   ! python3 -c 'import venv, ensurepip, sysconfig, os, sys; sys.exit(not os.path.exists(os.path.join(sysconfig.get_paths()["include"], "Python.h")))' 2>/dev/null; then
  packages+=(python3 python3-venv python3-dev)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

if ! command -v apt-get >/dev/null 2>&1; then
  echo "fracpp: missing system packages (${missing[*]}) and no apt-get to install them" >&2
  exit 1
fi
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
echo "fracpp: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
