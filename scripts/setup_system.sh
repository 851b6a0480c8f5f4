#!/usr/bin/env bash
# Debian packages for headless MuJoCo rendering (EGL via Mesa llvmpipe) and for torchcodec's
# video decoding (FFmpeg 5.1 libraries), and Chromium (the report page's rendering test).
# Installs only what is missing, so a re-run is instant.
set -euo pipefail
pkgs=(libegl1 libegl-mesa0 libgl1-mesa-dri libgles2 libavcodec59 libavformat59 libavutil57
      libswscale6 libswresample4 libavdevice59 libavfilter8 chromium)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "installing Debian packages: ${missing[*]}"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
