#!/usr/bin/env bash
# Installs the Debian 12 packages slosh builds and runs with (as root, or through sudo).
# Skips apt entirely when every package is already installed, so it also runs unprivileged there.
# Arguments: more packages to install (scripts/test.sh adds chromium for the browser test).
set -euo pipefail

PACKAGES=(build-essential cmake pkg-config libeigen3-dev libsuitesparse-dev libosmesa6-dev
          libglm-dev libstb-dev ffmpeg nlohmann-json3-dev libcli11-dev libgtest-dev
          fonts-dejavu-core zlib1g-dev git "$@")

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all packages present"
  exit 0
fi

SUDO=()
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps: run as root (missing: ${missing[*]})" >&2; exit 1; }
  SUDO=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${SUDO[@]}" apt-get update
"${SUDO[@]}" apt-get install -y --no-install-recommends "${PACKAGES[@]}"
