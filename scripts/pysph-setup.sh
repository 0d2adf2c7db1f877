#!/usr/bin/env bash
# Installs PySPH 1.0b2 (an SPH code written by others, on PyPI) into .venv-pysph, for the
# independent reference run of scripts/pysph_towed_box.py (docs/validation.md, section 14).
# Neither the build nor the tests need it. PySPH compiles its kernels with Cython and the
# system's C++ compiler (g++) on first use; the install itself takes a few minutes.
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ ! -x .venv-pysph/bin/python ]] || ! .venv-pysph/bin/python -c "import pysph" 2>/dev/null; then
  python3 -m venv .venv-pysph
  .venv-pysph/bin/pip install --quiet --disable-pip-version-check "pysph==1.0b2" "numpy" "matplotlib"
fi
.venv-pysph/bin/python -c "import pysph; print('PySPH', pysph.__version__, 'in .venv-pysph')"
