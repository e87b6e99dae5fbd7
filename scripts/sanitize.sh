#!/usr/bin/env bash
# The sanitizer half of CI (.ci/run): vkservo built with clang under AddressSanitizer,
# LeakSanitizer and UndefinedBehaviorSanitizer (in build-asan, or SANITIZE_BUILD_DIR),
# the whole test suite run on the system lavapipe under them and the validation layers,
# then every libFuzzer target for FUZZ_SECONDS each (scripts/fuzz.sh). Any report fails.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
build_dir=${SANITIZE_BUILD_DIR:-build-asan}
# VKSERVO_WERROR=1 (CI): any clang warning fails the build, as any gcc one does.
werror=OFF
[ "${VKSERVO_WERROR:-0}" = 1 ] && werror=ON
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DVKSERVO_FUZZ=ON -DVKSERVO_BUILD_BENCH=OFF -DVKSERVO_WERROR=$werror
cmake --build "$build_dir" -j "$(nproc)"
source scripts/sanitizer_env.sh
# The Vulkan loader unloads the driver and the validation layer when an instance goes:
# what they keep for the process's life then looks leaked, from "<unknown module>"
# (320 bytes in 3 blocks in every device test, ~0.5-1 MB where LLVM compiled shaders).
# Loaded from the start they stay and the driver's memory stays reachable; what the
# validation layer itself leaks is suppressed (tests/lsan.supp, with the evidence).
# vkservo's own allocations are checked in full.
export LD_PRELOAD="libvulkan_lvp.so libVkLayer_khronos_validation.so"
# One test abandons in-flight work to the driver on purpose (its context goes first): the
# driver's memory for that work is left, so that test runs without the leak check.
abandons=FaultTest.AContextDestroyedWhileItsWorkRunsLeaksInsteadOfCrashing
# The two full-size networks (their CPU reference alone: 3 and over 5 minutes under ASan)
# run in the plain suite; their paths (weights split over bindings included) are the
# small networks' and DenseSplit's, which run here.
full_size='SiameseProgramTest.FullPaperNetworkMatchesTheReference|FullVsnet\.'
# The op and network suites again under lower device limits (limits.*: over 8 CPU-minutes
# under ASan) run in the plain suite; the kernel choices they exercise are unit-tested here
# (ConvKernelChoice.*, DeviceLimits.*).
profiles='^limits\.'
ctest --test-dir "$build_dir" -j "$(nproc)" --output-on-failure -E "^$abandons\$|$full_size|$profiles"
ASAN_OPTIONS="$ASAN_OPTIONS:detect_leaks=0" ctest --test-dir "$build_dir" --output-on-failure -R "^$abandons\$"
BUILD_DIR="$build_dir" bash scripts/fuzz.sh
