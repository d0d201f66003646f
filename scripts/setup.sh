#!/usr/bin/env bash
# One command from a fresh Debian 12 machine (as root) to a result:
#   bash scripts/setup.sh run    install missing packages, build, run the default case
#   bash scripts/setup.sh test   install missing packages, build, run the whole test suite
# Packages come from Debian only; nothing is downloaded at configure or build time.
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-run}
case "$mode" in run | test | sanitize) ;; *) echo "usage: $0 [run|test|sanitize]" >&2; exit 2 ;; esac

packages=(g++ cmake ninja-build pkg-config
  libeigen3-dev libfcl-dev libccd-dev libassimp-dev libcgal-dev
  libgtest-dev libgmock-dev libbenchmark-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libsimbody-dev)  # Simbody: the peer in the contact benchmark only
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo=sudo
  echo "installing: ${missing[*]}"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

jobs=$(nproc)
if [ "$mode" = sanitize ]; then
  # the whole suite again under AddressSanitizer + UndefinedBehaviorSanitizer, its own build
  cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMJM_SANITIZE=ON \
    -DMJM_BUILD_BENCHMARKS=OFF
  cmake --build build-asan -j"$jobs"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
    UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$PWD/scripts/ubsan-suppressions.txt" \
    ctest --test-dir build-asan --output-on-failure -j"$jobs" --timeout 900
  exit $?
fi
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build build -j"$jobs"

if [ "$mode" = run ]; then
  # the head-neck validation: NBDL 15 g frontal, then the per-channel comparison
  ./build/bin/mjm run cases/headneck/nbdl_15g.yaml -o out/headneck_nbdl_15g --overwrite
  ./build/bin/mjm compare out/headneck_nbdl_15g --reference cases/headneck/reference/nbdl_15g.yaml
else
  ctest --test-dir build --output-on-failure -j"$jobs"
fi
