#!/usr/bin/env bash
# Builds and runs the whole test suite under the Vulkan validation layers.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
build_dir=${BUILD_DIR:-build}
ctest --test-dir "$build_dir" -j "$(nproc)" --output-on-failure
