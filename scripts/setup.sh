#!/usr/bin/env bash
# Set up a fresh machine: the Debian packages open3d's offscreen rendering needs (EGL/Mesa,
# no display required), then a virtual environment with the project and its dev tools.
set -euo pipefail
cd "$(dirname "$0")/.."

# espeak-ng: the speech of BML blocks (docs/bml.md); without it a speaking-rate model times speech
apt_packages=(libusb-1.0-0 libgl1 libegl1 mesa-vulkan-drivers espeak-ng)
missing=()
for p in "${apt_packages[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
if ((${#missing[@]})); then
  sudo_=""
  [ "$(id -u)" -eq 0 ] || sudo_="sudo"
  $sudo_ apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_ apt-get install -y -qq "${missing[@]}" >/dev/null
fi

python3 -m venv .venv
.venv/bin/pip install -q -e '.[dev]' --config-settings editable_mode=strict
