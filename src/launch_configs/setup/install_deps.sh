#!/usr/bin/env bash
# Installs the Debian packages listed in setup/debian-packages.txt that are not yet installed, and the
# C++ QP solver wheel from PyPI (see setup/pip-packages.txt). Idempotent: a second run installs nothing.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
export DEBIAN_FRONTEND=noninteractive

mapfile -t wanted < <(sed -e 's/#.*//' -e 's/[[:space:]]//g' "$here/debian-packages.txt" | grep -v '^$')
missing=()
for p in "${wanted[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "[setup] installing ${#missing[@]} Debian packages: ${missing[*]}"
  SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO=sudo
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "[setup] all ${#wanted[@]} Debian packages present"
fi

# PyPI C++ wheels (cmeel prefix) for libraries Debian does not ship.
if [[ -f "$here/pip-packages.txt" ]]; then
  prefix="$here/../../../build/third_party"
  mkdir -p "$prefix"
  prefix=$(cd "$prefix" && pwd)
  while read -r spec; do
    spec=${spec%%#*}; spec=${spec//[[:space:]]/}
    [[ -z $spec ]] && continue
    name=${spec%%==*}
    stamp="$prefix/.installed-${spec}"
    if [[ -f $stamp ]]; then continue; fi
    echo "[setup] installing $spec from PyPI into $prefix"
    /usr/bin/python3 -m pip install --quiet --disable-pip-version-check --no-deps --target "$prefix" "$spec" \
      --break-system-packages 2>/dev/null \
      || /usr/bin/python3 -m pip install --quiet --disable-pip-version-check --no-deps --target "$prefix" "$spec"
    touch "$stamp"
  done < "$here/pip-packages.txt"
fi
