#!/usr/bin/env bash
# Installs the Debian packages the tests need when they are missing: Mesa EGL (offscreen
# rendering without a GPU or display), OSMesa (the software fallback) and chromium (the
# headless browser that checks `rotclone report` pages).
set -euo pipefail
packages=""
if ! { ldconfig -p | grep -q 'libEGL_mesa.so' && ldconfig -p | grep -q 'libEGL.so.1'; }; then
  packages="$packages libegl1 libegl-mesa0 libgl1-mesa-dri libgles2"
fi
if ! ldconfig -p | grep -q 'libOSMesa.so'; then
  packages="$packages libosmesa6"
fi
if ! command -v chromium >/dev/null; then
  packages="$packages chromium"
fi
if [ -z "$packages" ]; then
  exit 0
fi
if [ "$(id -u)" != 0 ]; then
  echo "missing system packages: run 'sudo apt-get install -y$packages'" >&2
  exit 1
fi
apt-get update -qq
DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $packages
