#!/usr/bin/env bash
# The project's test command (README; .ci/run calls it). On a fresh machine it installs what the
# tests need, then runs:
#   1. cargo fmt --check, cargo clippy -D warnings, cargo doc (kept clean by project rule);
#   2. cargo test --profile ci --workspace (unit tests, validation at CI resolution, determinism,
#      resume, error handling);
#   3. an independent reader check: the `vtk` Python package opens a run's particle files.
set -euo pipefail
cd "$(dirname "$0")/.."

# Python with the vtk package, in a project-local virtual environment.
if [[ ! -x .venv/bin/python ]] || ! .venv/bin/python -c "import vtk" 2>/dev/null; then
  python3 -m venv .venv
  .venv/bin/pip install --quiet --disable-pip-version-check "vtk>=9.2" "numpy"
fi
# A system font for the text of the PNG figures (the plots are drawn without text otherwise).
if [[ ! -e /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf ]] && command -v apt-get >/dev/null && [[ $(id -u) == 0 ]]; then
  (apt-get update -qq && apt-get install -y -qq fonts-dejavu-core) >/dev/null 2>&1 || echo "note: could not install fonts-dejavu-core; figures will have no text"
fi

cargo fmt --all -- --check
# The `ci` profile (Cargo.toml): release optimisation, built several times faster than `release`.
cargo clippy --profile ci --workspace --all-targets -- -D warnings
RUSTDOCFLAGS="-D warnings" cargo doc --profile ci --workspace --no-deps --quiet
cargo test --profile ci --workspace

# Independent reader: a short still-water run, opened with VTK's XML reader.
run=target/vtk-check
rm -rf "$run"
target/ci/boomsph run still-water --quiet --out "$run" --set time.end=0.02 --set time.output=0.01
.venv/bin/python scripts/check_vtp.py "$run"
echo "vtk: 1 passed, 0 failed"
