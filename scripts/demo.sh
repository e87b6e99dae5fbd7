#!/usr/bin/env bash
# The main job: build, list the Vulkan devices, run every layer of the paper's network on
# the chosen one (lavapipe when there is no GPU), checked on the CPU, then a simulated
# servo run from a random start (an oracle estimator until a trained model ships).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
build_dir=${BUILD_DIR:-build}
"$build_dir/apps/vkservo" devices
"$build_dir/apps/vkservo" smoke
"$build_dir/apps/vkservo" servo --sim --estimator oracle --connector A2 --seed "${SEED:-1}" --out "$build_dir/servo-demo"
