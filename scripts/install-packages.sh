#!/usr/bin/env bash
# Installs the Debian packages given as arguments that are not installed yet (as root).
# Usage: bash scripts/install-packages.sh PKG...
set -euo pipefail
missing=""
for p in "$@"; do dpkg -s "$p" >/dev/null 2>&1 || missing="$missing $p"; done
if [ -n "$missing" ]; then
  echo "installing:$missing"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $missing
fi
