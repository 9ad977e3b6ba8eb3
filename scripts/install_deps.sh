#!/usr/bin/env bash
# Installs every Debian 12 package leash needs to build, test, benchmark and report, and for the
# sanitizer + fuzzing step of CI (scripts/test.sh --sanitize): clang, its sanitizer and libFuzzer
# runtimes (libclang-rt-dev) and llvm-symbolizer (llvm) for readable reports; lld, the linker both builds
# use when it is installed (LEASH_USE_LLD).
# slurm-wlm and munge: the single-node Slurm of the sharded-sweep test (tests/scripts/test_slurm.py);
# ompl-demos: OMPL's ompl_benchmark_statistics, which the Planner Arena export test runs on its database.
# Idempotent: packages already present are skipped by apt; safe to run repeatedly. Needs root.
set -euo pipefail

PACKAGES=(
  build-essential cmake git pkg-config
  libeigen3-dev libopencv-dev libpcl-dev libopenmpi-dev libompl-dev libfcl-dev liboctomap-dev
  nlohmann-json3-dev libyaml-cpp-dev libcli11-dev libspdlog-dev libfmt-dev libsqlite3-dev libtbb-dev
  libgtest-dev libgmock-dev libbenchmark-dev libboost-dev
  python3 python3-matplotlib python3-numpy python3-jsonschema python3-yaml
  librosbag-dev libsensor-msgs-dev libnav-msgs-dev pluginlib-dev libclass-loader-dev librcpputils-dev libbz2-dev libroslz4-dev
  librcutils-dev libament-index-cpp-dev
  clang libclang-rt-dev llvm lld
  slurm-wlm munge ompl-demos
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install_deps: installing ${#missing[@]} missing packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install_deps: done"
