#!/usr/bin/env bash
# Builds and runs the whole test suite under the Vulkan validation layers, then the device
# tests (label "device") again on Mesa 25's lavapipe where scripts/setup_lavapipe25.sh has
# fetched it: the two lavapipe generations Debian users meet.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
build_dir=${BUILD_DIR:-build}
ctest --test-dir "$build_dir" -j "$(nproc)" --output-on-failure
mesa25=${VKSERVO_MESA25_DIR:-$PWD/.deps/mesa-25}
if [ -f "$mesa25/env.sh" ]; then
  echo "test: the device tests again on $(basename "$mesa25") lavapipe"
  (source "$mesa25/env.sh" && ctest --test-dir "$build_dir" -j "$(nproc)" --output-on-failure -L device)
else
  echo "test: Mesa 25 lavapipe not installed (scripts/setup_lavapipe25.sh): the system lavapipe only"
fi
