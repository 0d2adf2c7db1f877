#!/usr/bin/env python3
"""Shepard sums at mDBC ghost nodes beside a free surface and in a wet corner (docs/physics.md,
mDBC, "Dry walls and the free-surface contact line"; the unit test
`boundary::mdbc::tests::the_wall_above_the_water_is_dry_and_a_wet_corner_wet_at_every_kernel`
checks the same in CI).

A tank's left wall (`layers` columns at x < 0, carried on below the floor) and floor z < 0 on a
square lattice of spacing dp = 1, water filling x > 0 up to z = 20. For each wall particle the
ghost node is its mirror across the wall's face. Prints the ghost's fluid sum S = sum V W over
the water, its solid sum over the wall particles, and the fluid fraction S / (1 - solid) that
`mdbc::wetness` tests, for the wall rows from two below the top water row to two above it, and
for particles of the floor corner. The fluid sum alone depends on how far the ghost is from the
wall and falls as low in a wet corner as above the water at the larger kernels; the fraction is
the same for every layer and 1 in a wet corner.

Usage: wet_fraction.py [COEFH ...]   (default 1.0 1.2 1.5 1.75 2.0, with ceil(2h/dp - 1) layers)
Needs numpy (`scripts/test.sh` installs it into .venv)."""
import math
import sys

import numpy as np


def wendland(r, h):
    """Wendland C2 in 2D, 7/(4 pi h^2) (1 - q/2)^4 (2q + 1) for q = r/h < 2."""
    q = r / h
    return np.where(q < 2.0, 7.0 / (4.0 * math.pi * h * h) * (1.0 - q / 2.0) ** 4 * (2.0 * q + 1.0), 0.0)


def main():
    coefhs = [float(a) for a in sys.argv[1:]] or [1.0, 1.2, 1.5, 1.75, 2.0]
    for coefh in coefhs:
        h = coefh * math.sqrt(2.0)
        layers = max(1, math.ceil(2.0 * h - 1.0 - 1e-9))
        ii, jj = np.meshgrid(np.arange(-layers, 40), np.arange(-layers, 30), indexing="ij")
        pts = np.stack([ii.ravel() + 0.5, jj.ravel() + 0.5], axis=1)
        solid = (pts[:, 0] < 0) | (pts[:, 1] < 0)
        fluid = ~solid & (pts[:, 1] < 20)

        def sums(g):
            w = wendland(np.hypot(pts[:, 0] - g[0], pts[:, 1] - g[1]), h)
            return w[fluid].sum(), w[solid].sum()

        print(f"coefh {coefh}, {layers} wall layers")
        for dz in [-2, -1, 0, 1, 2]:
            z = 19.5 + dz
            cells = []
            for lay in range(layers):
                f, s = sums((lay + 0.5, z))
                cells.append(f"S {f:.3f} fraction {f / (1 - s):.3f}")
            label = "top water row" if dz == 0 else f"{dz:+d} row(s)"
            print(f"  side wall, {label:>13}: " + "; ".join(cells))
        for i, j in [(-1, -1), (-1, 0), (0, -1), (-2, -2), (-1, 1)]:
            b = (i + 0.5, j + 0.5)
            g = (abs(b[0]) if i < 0 else b[0], abs(b[1]) if j < 0 else b[1])
            f, s = sums(g)
            print(f"  floor corner particle ({i}, {j}): S {f:.3f} solid {s:.3f} fraction {f / (1 - s):.3f}")


if __name__ == "__main__":
    main()
