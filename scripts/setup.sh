#!/usr/bin/env bash
# Installs the Debian 12 packages vkservo needs to build, test and benchmark.
# Safe to run twice: only missing packages are installed, and apt is not
# touched at all when everything is already there. Then Mesa 25's lavapipe, beside the
# system's, in .deps/mesa-25 (scripts/setup_lavapipe25.sh).
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers vulkan-tools
  glslang-tools
  libeigen3-dev libopencv-dev
  libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev
  libonnx-dev libprotobuf-dev protobuf-compiler
  python3-numpy python3-onnx python3-opencv python3-torch python3-tqdm python3-matplotlib
  python3-dev pybind11-dev python3-pytest python3-torchvision python3-flake8
  python3-hypothesis python3-venv python3-pip python3-setuptools python3-wheel   # `pip install ./python` into a venv, offline
  libtcmalloc-minimal4
  time   # bench/cold_start.py: the peak memory of one process (GNU time)
  libopenblas0-openmp   # torch's dense layers: Debian's reference BLAS makes a training step ~1.45x slower (bench/train_step.py)
  clang libclang-rt-14-dev llvm-14 clang-format
  # ROS 1 for ros/vkservo_ros and its test (roscore, rosbag, the messages; Python parts for the test)
  ros-core libroscpp-dev libimage-transport-dev libcv-bridge-dev libtf2-ros-dev librosbag-dev
  libgeometry-msgs-dev libsensor-msgs-dev libstd-msgs-dev libstd-srvs-dev libdiagnostic-msgs-dev
  python3-rostest python3-rosbag python3-rospy python3-sensor-msgs python3-geometry-msgs python3-std-msgs
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages already installed"
elif [ "$(id -u)" -ne 0 ]; then
  echo "setup: missing packages: ${missing[*]}" >&2
  echo "setup: run this script as root (or with sudo) to install them" >&2
  exit 1
else
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The second lavapipe generation, project-local (never fatal: without it, one generation).
bash "$(dirname "$0")/setup_lavapipe25.sh"
