#!/usr/bin/env bash
# Brings Mesa 25's lavapipe (Debian bookworm-backports) into a project-local folder, beside
# the system's Mesa 22.3, so tests and benchmarks run on both generations. The system
# driver and apt's own lists are untouched: the packages are downloaded with a private
# list of sources (the system's Debian mirror, suite bookworm-backports) and unpacked with
# dpkg-deb. Safe to run twice. Without network it says so and leaves nothing half-made.
#   scripts/setup_lavapipe25.sh           -> .deps/mesa-25 (VKSERVO_MESA25_DIR to move it)
#   source .deps/mesa-25/env.sh           -> VK_DRIVER_FILES and LD_LIBRARY_PATH for it
set -euo pipefail
cd "$(dirname "$0")/.."
dest=${VKSERVO_MESA25_DIR:-$PWD/.deps/mesa-25}
if [ -f "$dest/env.sh" ]; then
  echo "setup: Mesa 25 lavapipe already in $dest"
  exit 0
fi
if [ "$(id -u)" -ne 0 ]; then
  echo "setup: Mesa 25 lavapipe not fetched (run as root to fetch it); the system lavapipe only" >&2
  exit 0
fi

# The mirror the system already uses for Debian (deb822 or one-line sources).
mirror=$(awk '/^URIs:/ {print $2; exit}' /etc/apt/sources.list.d/debian.sources 2>/dev/null || true)
[ -n "$mirror" ] || mirror=$(awk '/^deb / {print $2; exit}' /etc/apt/sources.list 2>/dev/null || true)
if [ -z "$mirror" ]; then
  echo "setup: no Debian mirror in the apt sources; Mesa 25 lavapipe not fetched" >&2
  exit 0
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/lists/partial" "$work/cache/archives/partial" "$work/debs"
echo "deb $mirror bookworm-backports main" > "$work/sources.list"
apt_options=(-o "Dir::Etc::SourceList=$work/sources.list" -o Dir::Etc::SourceParts=/dev/null
             -o "Dir::State::Lists=$work/lists" -o "Dir::Cache=$work/cache" -o APT::Sandbox::User=root)
# lavapipe 25 needs libdrm 2.4.121 or later; bookworm has 2.4.114.
packages=(mesa-vulkan-drivers/bookworm-backports libdrm2/bookworm-backports libdrm-amdgpu1/bookworm-backports)
if ! (cd "$work/debs" && apt-get "${apt_options[@]}" -qq update && apt-get "${apt_options[@]}" -qq download "${packages[@]}"); then
  echo "setup: could not download Mesa 25 lavapipe from bookworm-backports; the system lavapipe only" >&2
  exit 0
fi

staging="$dest.partial"
rm -rf "$staging"
mkdir -p "$staging/root"
for deb in "$work"/debs/*.deb; do dpkg-deb -x "$deb" "$staging/root"; done
lib="$dest/root/usr/lib/x86_64-linux-gnu"
[ -f "$staging/root/usr/lib/x86_64-linux-gnu/libvulkan_lvp.so" ] || { echo "setup: no libvulkan_lvp.so in the package" >&2; exit 1; }
cat > "$staging/lvp_icd.json" <<JSON
{
    "file_format_version": "1.0.0",
    "ICD": { "library_path": "$lib/libvulkan_lvp.so", "api_version": "1.4.305" }
}
JSON
cat > "$staging/env.sh" <<ENV
# Source this to run vkservo on Mesa 25's lavapipe (only it: VK_DRIVER_FILES replaces the search).
export VK_DRIVER_FILES="$dest/lvp_icd.json"
export LD_LIBRARY_PATH="$lib\${LD_LIBRARY_PATH:+:\$LD_LIBRARY_PATH}"
ENV
rm -rf "$dest"
mv "$staging" "$dest"
echo "setup: Mesa 25 lavapipe ($(ls "$work"/debs | grep mesa)) in $dest"
