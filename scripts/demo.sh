#!/usr/bin/env bash
# The main job: build, list the Vulkan devices, and run every layer of the paper's
# network on the chosen one (lavapipe when there is no GPU), checked on the CPU.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
build_dir=${BUILD_DIR:-build}
"$build_dir/apps/vkservo" devices
"$build_dir/apps/vkservo" smoke
