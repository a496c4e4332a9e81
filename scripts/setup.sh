#!/usr/bin/env bash
# Installs sim2d3d on a fresh Debian/Ubuntu machine: the system GL libraries for headless rendering
# (EGL, with OSMesa as fallback), skipping what is present, then the Python package.
#   bash scripts/setup.sh          # the package (editable) with its runtime dependencies
#   bash scripts/setup.sh test     # ... plus the test extras
set -euo pipefail
cd "$(dirname "$0")/.."
extras="${1:-}"

sys_pkgs=(libegl1 libegl-mesa0 libgl1-mesa-dri libgl1 libosmesa6 libglib2.0-0)
missing=()
if command -v dpkg-query >/dev/null 2>&1; then
  for p in "${sys_pkgs[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
else
  echo "setup: no dpkg here; make sure EGL (Mesa) or OSMesa is installed for headless rendering." >&2
fi
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" = 0 ]; then
    echo "setup: installing system packages: ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
    echo "setup: installing system packages with sudo: ${missing[*]}"
    sudo -n apt-get update -qq
    sudo -n DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  else
    echo "setup: not root, cannot install: ${missing[*]}" >&2
    echo "setup: ask an administrator to run: sudo apt-get install ${missing[*]}" >&2
    echo "setup: continuing; rendering needs EGL (libegl1 libgl1-mesa-dri) or OSMesa (libosmesa6)." >&2
  fi
fi

PY="${PYTHON:-python3}"
spec="."
[ -n "$extras" ] && spec=".[${extras}]"
echo "setup: pip install -e '$spec'"
"$PY" -m pip install -q --disable-pip-version-check -e "$spec"
