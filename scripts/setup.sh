#!/usr/bin/env bash
# Set up a fresh machine: the Debian packages open3d's offscreen rendering needs (EGL/Mesa,
# no display required), then a virtual environment with the project and its dev tools.
set -euo pipefail
cd "$(dirname "$0")/.."

# espeak-ng: the speech of BML blocks (docs/bml.md); without it a speaking-rate model times speech
# chromium, chromium-driver: the web viewer's tests run the page in a real browser
apt_packages=(libusb-1.0-0 libgl1 libegl1 mesa-vulkan-drivers espeak-ng chromium chromium-driver)
# node and npm: the Khronos glTF validator that checks the glTF export in the tests
command -v npm >/dev/null 2>&1 || apt_packages+=(nodejs npm)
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
# the Khronos glTF validator (npm), beside the environment, for the tests
[ -e .venv/node/node_modules/gltf-validator/index.js ] ||
  npm install --silent --no-audit --no-fund --prefix .venv/node gltf-validator@2.0.0-dev.3.10
