#!/usr/bin/env bash
# Installs OpenFOAM (Debian's `openfoam` package, v1912) for the mesh-based reference run of
# scripts/openfoam_towed_box.py (docs/validation.md, section 14). Neither the build nor the
# tests need it. Needs root for apt-get; prints the line to source before running its tools.
set -euo pipefail
if ! command -v interFoam >/dev/null; then
  if [[ $(id -u) != 0 ]]; then
    echo "OpenFOAM is not installed; run this script as root (it uses apt-get)" >&2
    exit 1
  fi
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq openfoam >/dev/null
fi
echo "OpenFOAM installed: run 'source /usr/share/openfoam/etc/bashrc' in the shell that runs blockMesh, setFields and interFoam"
