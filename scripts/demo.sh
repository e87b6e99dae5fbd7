#!/usr/bin/env bash
# The main job: build, list the Vulkan devices, run every layer of the paper's network on
# the chosen one (lavapipe when there is no GPU) against the CPU, then the servo demo:
# the shipped models (coarse, then fine for the last steps, with the level base's tilt
# known) drive the simulated arm from a random start several cm and tens of degrees away
# to the held-out connector A2, printing each iteration, the final error and the
# insertion verdict, and writing the image strip and error plot.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
build_dir=${BUILD_DIR:-build}
model=${MODEL:-models/paper-w025.onnx}
fine_model=${FINE_MODEL:-models/fine-w025.onnx}
wide_model=${WIDE_MODEL:-models/wide-w025.onnx}
"$build_dir/apps/vkservo" devices
"$build_dir/apps/vkservo" smoke
rm -rf "$build_dir/servo-demo"  # the demo's own output: servo never writes over a directory
# The base is level (as in the paper's rig), so the tilt of the goal comes from the arm's
# kinematics and the network's image evidence goes into x, y, z and yaw (--known-tilt);
# the wide model answers while the goal is far, the fine model takes over for the last steps.
"$build_dir/apps/vkservo" servo --sim --model "$model" --wide-model "$wide_model" --fine-model "$fine_model" --known-tilt \
    --connector "${CONNECTOR:-A2}" --seed "${SEED:-1}" --offset-mm 30 --offset-deg 20 --out "$build_dir/servo-demo" ||
  echo "demo: the servo run did not converge (see above); the shipped model's limits are in docs/evaluation.md"
echo "demo: images in $build_dir/servo-demo/strip.png and errors.png"
