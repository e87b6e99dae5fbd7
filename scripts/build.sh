#!/usr/bin/env bash
# Installs what is missing (scripts/setup.sh), then configures and builds vkservo in
# ./build (override with BUILD_DIR). Extra arguments go to cmake's configure step;
# VKSERVO_WERROR=1 (set by .ci/run) makes every compiler warning an error.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
build_dir=${BUILD_DIR:-build}
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=${BUILD_TYPE:-RelWithDebInfo} \
  -DVKSERVO_WERROR=$([ "${VKSERVO_WERROR:-0}" = 1 ] && echo ON || echo OFF) "$@"
cmake --build "$build_dir" -j "$(nproc)"
