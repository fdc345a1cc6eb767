#!/usr/bin/env bash
# Installs exactly the Debian packages that ltsg's build and tests need. Idempotent: returns at
# once when everything is present; otherwise one non-interactive apt-get install (root or sudo).
set -euo pipefail

packages=(
  g++ cmake make git pkg-config ccache lld  # lld: faster links (README "Development")
  libeigen3-dev libcli11-dev libtomlplusplus-dev nlohmann-json3-dev libfmt-dev
  libgtest-dev libbenchmark-dev
  libopenmpi-dev openmpi-bin libhdf5-dev
  clang-14 libclang-rt-14-dev clang-tidy-14 cppcheck
  libtorch-dev                      # training only (ltsg-train); 1.13.1, CPU
  help2man hyperfine                # the man page; start-up benchmarks (make bench-startup)
  python3-matplotlib python3-numpy  # ltsg report plots through /usr/bin/python3
  python3-dev pybind11-dev python3-pytest  # the Python module (python/) and its tests
  python3-nbclient python3-nbformat python3-ipykernel  # executes examples/python/*.ipynb
  libssl-dev                        # SHA-256 through OpenSSL's EVP (trajectory hashes)
  python3-h5py python3-plotly       # ltsg report reads results.h5, writes report.html
  python3-pandas python3-xarray     # Mission.to_pandas(), Campaign.to_xarray() and their tests
  python3-astropy                   # the OEM test checks its time tags against astropy
  python3-mypy                      # make test type-checks the Python API's stubs
  chromium                          # the report test opens report.html in a headless browser
  coinor-libclp-dev                 # the MPC peer's LP solver (ltsg::mpc, docs/peers.md)
  g++-aarch64-linux-gnu g++-arm-linux-gnueabihf qemu-user  # flight targets, run under qemu (docs/flight.md)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then sudo="sudo -n"; else
    echo "install-deps: need root (or sudo) to install: ${missing[*]}" >&2
    exit 1
  fi
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq < /dev/null
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" < /dev/null
echo "install-deps: done"
