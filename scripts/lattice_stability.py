#!/usr/bin/env python3
"""Stability of a particle lattice under a uniform positive pressure P with boomsph's symmetric
pressure term and the Wendland C2 kernel (docs/validation.md, sections 5 and 10; the unit test
`kernel::tests::lattice_stability_under_pressure_by_coefh` checks the same figures in CI).

Under a uniform P the pressure term is the force of the potential U = (2 P m^2 / rho^2) sum over
pairs of W(r_ab), so a lattice is stable against a displacement wave of wave vector k only where
the dynamical matrix D(k) = sum_b (1 - cos k.r_b) Hess W(r_b) is positive. Displacements along k
(compression) are held by the equation of state, which this leaves out by adding a large
stiffness along k; what is left is the transverse (shear) branch, the one that makes columns or
rows of particles slide. Prints, for each lattice and coefh (h = coefh sqrt(2) dp), the smallest
eigenvalue over a grid of k in the Brillouin zone relative to sum_b |W''(r_b)| (0: stable; a
negative value: the lattice rearranges under pressure) and the k where it is reached (in units
of the reciprocal lattice vectors).

Usage: lattice_stability.py [COEFH ...]   (default 1.0 1.2 1.35 1.5 1.75 2.0)
Needs numpy (`scripts/test.sh` installs it into .venv)."""
import sys

import numpy as np


def wendland_derivatives(q):
    """W'(q) and W''(q) of the Wendland C2 kernel (1 - q/2)^4 (2q + 1), unnormalised, q = r/h."""
    inside = q < 2.0
    d1 = np.where(inside, -5.0 * q * (1.0 - q / 2.0) ** 3, 0.0)
    d2 = np.where(inside, -5.0 * (1.0 - q / 2.0) ** 3 + 7.5 * q * (1.0 - q / 2.0) ** 2, 0.0)
    return d1, d2


def lattice(kind, reach=8):
    """Neighbour vectors (dp = 1) and primitive vectors of a lattice with one particle per dp^2."""
    if kind == "square":
        a1, a2 = np.array([1.0, 0.0]), np.array([0.0, 1.0])
    elif kind == "hexagonal":
        s = np.sqrt(2.0 / np.sqrt(3.0))
        a1, a2 = np.array([s, 0.0]), np.array([s / 2.0, s * np.sqrt(3.0) / 2.0])
    else:
        raise SystemExit(f"unknown lattice {kind}")
    ij = np.array([(i, j) for i in range(-reach, reach + 1) for j in range(-reach, reach + 1) if (i, j) != (0, 0)])
    return ij[:, :1] * a1 + ij[:, 1:] * a2, a1, a2


def smallest_shear_eigenvalue(kind, coefh, nk=60):
    h = coefh * np.sqrt(2.0)
    r, a1, a2 = lattice(kind)
    dist = np.hypot(r[:, 0], r[:, 1])
    e = r / dist[:, None]
    d1, d2 = wendland_derivatives(dist / h)
    radial, tangential = d2 / h**2, d1 / (h * dist)
    ee = e[:, :, None] * e[:, None, :]
    hess = radial[:, None, None] * ee + tangential[:, None, None] * (np.eye(2)[None] - ee)
    scale = np.abs(radial).sum()
    recip = 2.0 * np.pi * np.linalg.inv(np.array([a1, a2])).T
    best = (np.inf, None)
    for f1 in np.arange(nk) / nk:
        for f2 in np.arange(nk) / nk:
            k = f1 * recip[0] + f2 * recip[1]
            d = ((1.0 - np.cos(r @ k))[:, None, None] * hess).sum(axis=0)
            kn = np.hypot(*k)
            if kn > 0.0:
                d += 1e3 * scale * np.outer(k, k) / kn**2
            lam = np.linalg.eigvalsh(d)[0] / scale
            if lam < best[0]:
                best = (lam, (f1, f2))
    return best


def main():
    coefhs = [float(a) for a in sys.argv[1:]] or [1.0, 1.2, 1.35, 1.5, 1.75, 2.0]
    print("lattice    coefh  smallest eigenvalue / sum|W''|  at k (reciprocal units)")
    for kind in ("square", "hexagonal"):
        for c in coefhs:
            lam, k = smallest_shear_eigenvalue(kind, c)
            verdict = "stable" if lam > -1e-9 else "unstable"
            print(f"{kind:10s} {c:5.2f}  {lam:+.2e} ({verdict:8s})  ({k[0]:.3f}, {k[1]:.3f})")


if __name__ == "__main__":
    main()
