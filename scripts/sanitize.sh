#!/usr/bin/env bash
# The sanitizer half of CI (.ci/run): vkservo built with clang under AddressSanitizer,
# LeakSanitizer and UndefinedBehaviorSanitizer (in build-asan, or SANITIZE_BUILD_DIR),
# the whole test suite run on the system lavapipe under them and the validation layers,
# then every libFuzzer target for FUZZ_SECONDS each (scripts/fuzz.sh). Any report fails.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
build_dir=${SANITIZE_BUILD_DIR:-build-asan}
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DVKSERVO_FUZZ=ON -DVKSERVO_BUILD_BENCH=OFF
cmake --build "$build_dir" -j "$(nproc)"
source scripts/sanitizer_env.sh
ctest --test-dir "$build_dir" -j "$(nproc)" --output-on-failure
BUILD_DIR="$build_dir" bash scripts/fuzz.sh
