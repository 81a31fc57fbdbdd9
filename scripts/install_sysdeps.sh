#!/usr/bin/env bash
# Installs the Debian packages for offscreen rendering (Mesa EGL) when they are missing.
set -euo pipefail
if ldconfig -p | grep -q 'libEGL_mesa.so' && ldconfig -p | grep -q 'libEGL.so.1'; then
  exit 0
fi
packages="libegl1 libegl-mesa0 libgl1-mesa-dri libgles2"
if [ "$(id -u)" != 0 ]; then
  echo "Mesa EGL is missing: run 'sudo apt-get install -y $packages'" >&2
  exit 1
fi
apt-get update -qq
DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $packages
