#!/usr/bin/env bash
# Instructions per fluid particle-step of the bench case on one thread, from valgrind's callgrind:
# the difference between runs of S1 and S2 steps, divided by (S2 - S1) x fluid particles, so that
# set-up costs cancel. Usage: scripts/instructions-per-step.sh [dp] [S1] [S2]
# (dp = 0.01 gives 20,000 fluid particles and runs in under a minute; the full bench dp = 0.004
# gives the same figure within a few per cent but takes ten times longer.) Further arguments are
# passed on as more --set values, e.g. physics.walls=mdbc fluids.water.tau_y=0.5.
set -euo pipefail
dp=${1:-0.01}
s1=${2:-4}
s2=${3:-8}
extra=()
for kv in "${@:4}"; do extra+=(--set "$kv"); done
[ ${#extra[@]} -gt 0 ] || extra=(--set physics.walls=dbc)
label="${*:4}"
label=${label:-physics.walls=dbc}
bin=${BOOMSPH:-target/release/boomsph}
command -v valgrind >/dev/null || { echo "valgrind is needed: apt-get install valgrind" >&2; exit 1; }
count() {
  valgrind --tool=callgrind --callgrind-out-file=/dev/null "$bin" bench --threads 1 --steps "$1" --set dp="$dp" "${extra[@]}" 2>&1 \
    | awk '/refs:/ {gsub(",", "", $NF); print $NF}'
}
fluid=$("$bin" bench --threads 1 --steps 1 --set dp="$dp" | tail -1 | python3 -c 'import json,sys; print(json.load(sys.stdin)["fluid_particles"])')
i1=$(count "$s1")
i2=$(count "$s2")
python3 -c "print(f'dp = $dp, $label, {int($fluid)} fluid particles: {($i2 - $i1) / (($s2 - $s1) * $fluid):.0f} instructions per particle-step (one thread)')"
