"""The water ahead of a box towed under water (scripts/cases/towed-box-lid.toml; docs/validation.md,
section 14, "A submerged box in a closed channel"): the share of the tow speed with which it moves
with the box, the channel's mean drift taken out, by window ahead of the box's front face (in box
heights) and by height band, at the given times.

    python3 scripts/flow_ahead_submerged.py RUN [TIME ...]

RUN is a boomsph run folder of that case (its parts.pvd and particle files); TIME defaults to 2 and
4 s. Needs numpy: `.venv/bin/python`, which `bash scripts/test.sh` sets up, has it. Not part of the
build or the tests.
"""

import sys
import xml.etree.ElementTree as ET

import numpy as np

from pysph_towed_box import read_vtp

SPEED = 0.3  # the tow speed (m/s), toward -x
HEIGHT = 0.1  # the box's height (m): the windows' unit
WINDOWS = [(0, 1), (1, 2), (2, 3), (4, 5), (8, 9)]
BANDS = [(0.85, 1.0), (0.65, 0.85), (0.55, 0.65), (0.45, 0.55), (0.35, 0.45), (0.15, 0.35)]


def shares(points, velocity, kind, dp):
    """Rows (band, [share or None per window]) for one particle file's arrays."""
    fluid, body = kind == 0, kind == 2
    x, z, u = points[fluid, 0], points[fluid, 1], velocity[fluid, 0]
    face = points[body, 0].min() - dp / 2
    share = -(u - u.mean()) / SPEED
    rows = []
    for z0, z1 in BANDS:
        cells = []
        for a0, a1 in WINDOWS:
            m = (face - x >= a0 * HEIGHT) & (face - x < a1 * HEIGHT) & (z >= z0) & (z < z1)
            cells.append(share[m].mean() if m.any() else None)
        rows.append(((z0, z1), cells))
    return rows, u.mean()


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    run = sys.argv[1]
    times = [float(t) for t in sys.argv[2:]] or [2.0, 4.0]
    frames = [(float(d.get("timestep")), d.get("file"))
              for d in ET.parse(f"{run}/parts.pvd").getroot().iter("DataSet")]
    first = read_vtp(f"{run}/{frames[0][1]}")
    z = np.sort(np.unique(np.round(first["Points"][first["Kind"] == 0, 1], 6)))
    dp = float(np.median(np.diff(z)))
    header = " ".join(f"{a0}-{a1}".rjust(7) for a0, a1 in WINDOWS)
    for target in times:
        t, f = min(frames, key=lambda fr: abs(fr[0] - target))
        a = read_vtp(f"{run}/{f}")
        rows, drift = shares(a["Points"], a["Velocity"], a["Kind"], dp)
        print(f"t = {t:.2f} s, mean drift {drift:+.4f} m/s; moving with the box, % of its speed, "
              f"windows ahead in box heights:")
        print(f"  z (m)      {header}")
        for (z0, z1), cells in rows:
            text = " ".join("      -" if c is None else f"{c * 100:6.1f}%" for c in cells)
            print(f"  {z0:.2f}-{z1:.2f}  {text}")


if __name__ == "__main__":
    main()
