#!/usr/bin/env python3
"""An independent SPH reference for the water held ahead of a towed box (docs/validation.md,
section 14, "Another SPH code holds the same water").

The towed-box case's geometry, towed the same way, run with PySPH (Ramachandran et al., a
different SPH code written by others): a box 0.3 x 0.2 m, heave and rotation locked at its 0.1 m
draft, towed toward -x at 0.3 m/s after a (1 - cos) ramp of 2 s, in 1 m of water over a periodic
10 m floor; Wendland C2 kernel (h = coefh sqrt(2) dp), Tait equation of state with
c0 = 20 sqrt(g H). Two of PySPH's formulations:

  --model wcsph  classic weakly-compressible SPH: continuity density, Monaghan's momentum
                 equation with artificial viscosity alpha, dummy wall particles whose density
                 comes from continuity and is kept at rho0 or above (PySPH's TaitEOSHGCorrection,
                 boomsph's DBC), no XSPH, no density diffusion, predictor-corrector steps;
  --model edac   PySPH's EDAC scheme for free surfaces (Ramachandran & Puri's entropically
                 damped artificial compressibility: pressure evolved by its own equation,
                 summation density, Adami's wall pressure and no-slip velocities).

Every 0.5 s it prints the flow ahead of the box the way boomsph's `validate towed-box` measures
it (validate_bodies::flow_ahead): in windows 0-1, 1-2, 2-3, 4-5 and 8-9 drafts ahead of the
front face, u/U in the box's frame in layers dp thick from the still level down (the water's
mean drift taken out), the depth from which the water comes on at half the tow speed or more
("dead depth") and the flux lost over the draft, the integral of (1 - u/U) ("deficit"; the
inviscid flow past a vertical plate loses 0.6-0.7 cm two to three drafts ahead). It also saves
the fluid's positions and velocities then (frame_TT.TT.npz in the output folder).

With --boomsph RUN it prints the same lines for a boomsph run folder instead (read from its
particle files; no PySPH needed), so that the two codes are measured by one piece of code:

  bash scripts/pysph-setup.sh                      # PySPH 1.0b2 into .venv-pysph (a few min)
  .venv-pysph/bin/python scripts/pysph_towed_box.py --model wcsph --dp 0.025 --alpha 0.05 \\
      --tend 4.1 -d runs/pysph-wcsph               # about 11 min on one core
  boomsph run towed-box --set dp=0.025 --set time.end=4.0 \\
      --set "bodies.0.x={ tow = -0.3, ramp = 2.0 }" --set bodies.0.z=locked \\
      --set physics.coefh=1.0 --set physics.viscosity=artificial --set physics.alpha=0.05 \\
      --set physics.density_diffusion=none --set physics.walls=dbc --threads 1 --out runs/pm
  .venv-pysph/bin/python scripts/pysph_towed_box.py --boomsph runs/pm --dp 0.025

(PySPH reports no line at its last step: run to --tend 4.1 for the line at 4.0 s.)
"""
import os
import re
import sys
import xml.etree.ElementTree as ET

import numpy as np

G, H, L, RHO0, GAMMA = 9.81, 1.0, 10.0, 1000.0, 7.0
C0 = 20.0 * np.sqrt(G * H)
U, RAMP = 0.3, 2.0
BX0, BX1, BY0, BY1 = 6.85, 7.15, 0.9, 1.1
WINDOWS = [(0, 1), (1, 2), (2, 3), (4, 5), (8, 9)]


def tow(t):
    """Speed (m/s) and distance (m) of the tow toward -x at time t (s): boomsph's ramp
    R(t) = (1 - cos(pi t / t_r)) / 2 (sph::bodies::ramp)."""
    if t < RAMP:
        r = 0.5 * (1 - np.cos(np.pi * t / RAMP))
        return U * r, U * (0.5 * t - RAMP / (2 * np.pi) * np.sin(np.pi * t / RAMP))
    return U, U * (t - 0.5 * RAMP)


def flow_ahead(x, z, u, bx, bz, dp, level):
    """The flow ahead of the body's front face, as validate_bodies::flow_ahead computes it, for
    the windows in WINDOWS (in drafts): a list of (dead depth m, flux deficit m), and the draft.
    x, z, u: the fluid's positions and x velocities; bx, bz: the body particles' positions."""
    face = bx.min() - dp / 2
    draft = level - (bz.min() - dp / 2)
    ahead = face - x
    depth = level - z
    uu = (U + (u - u.mean())) / U
    n = int(np.ceil(draft / dp)) + 1
    out = []
    for a0, a1 in WINDOWS:
        m = (ahead >= a0 * draft) & (ahead < a1 * draft) & (depth >= -dp) & (depth < n * dp)
        layer = (np.maximum(depth[m], 0.0) / dp).astype(int)
        full = [(layer == k).any() for k in range(n)]
        mean = [uu[m][layer == k].mean() if full[k] else 0.0 for k in range(n)]
        dead = next((k for k in range(n) if full[k] and mean[k] >= 0.5), n)
        overlap = [max(min(draft, (k + 1) * dp) - k * dp, 0.0) for k in range(n)]
        out.append((dead * dp, sum((1 - mean[k]) * overlap[k] for k in range(n))))
    return out, draft


def line(t, measures, draft):
    cells = "  ".join(f"{a0}-{a1}D: {d * 100:.1f}/{f * 100:.1f}" for (a0, a1), (d, f) in zip(WINDOWS, measures))
    return f"t {t:5.2f} s, draft {draft:.3f} m; dead depth / deficit (cm) {cells}"


def read_vtp(path):
    """The point arrays of one of boomsph's particle files (raw appended binary, each array
    preceded by its length in bytes as a little-endian u64; output.rs writes them so)."""
    b = open(path, "rb").read()
    i = b.index(b"<AppendedData")
    start = b.index(b"_", i) + 1
    types = {"Float32": "<f4", "Float64": "<f8", "UInt8": "u1", "Int32": "<i4", "UInt32": "<u4", "Int64": "<i8"}
    arrays = {}
    for m in re.finditer(r'<DataArray type="(\w+)" Name="(\w+)" NumberOfComponents="(\d+)" format="appended" '
                         r'offset="(\d+)"', b[:i].decode()):
        kind, name, nc, off = m.group(1), m.group(2), int(m.group(3)), int(m.group(4))
        size = int(np.frombuffer(b[start + off:start + off + 8], "<u8")[0])
        a = np.frombuffer(b[start + off + 8:start + off + 8 + size], types[kind])
        arrays[name] = a.reshape(-1, nc) if nc > 1 else a
    return arrays


def measure_boomsph(run, dp):
    """Prints flow_ahead every 0.5 s of a boomsph run folder (its parts.pvd and particle files):
    a towed-box run at this script's tow speed U (0.3 m/s), its body 0 the box."""
    if not os.path.exists(f"{run}/parts.pvd"):
        sys.exit(f"{run}: no parts.pvd (a boomsph run folder of the towed box is expected)")
    frames = [(float(d.get("timestep")), d.get("file")) for d in ET.parse(f"{run}/parts.pvd").getroot().iter("DataSet")]
    first = read_vtp(f"{run}/{frames[0][1]}")
    level = first["Points"][first["Kind"] == 0, 1].max() + dp / 2
    # The frame nearest each multiple of 0.5 s (output times fall on the first step past them).
    targets = np.arange(0.5, frames[-1][0] + 0.25, 0.5)
    for target in targets:
        t, f = min(frames, key=lambda fr: abs(fr[0] - target))
        a = read_vtp(f"{run}/{f}")
        p, v, k = a["Points"], a["Velocity"], a["Kind"]
        fl, body = k == 0, k == 2
        m, draft = flow_ahead(p[fl, 0], p[fl, 1], v[fl, 0], p[body, 0], p[body, 1], dp, level)
        print(line(t, m, draft), flush=True)


def hydrostatic(z):
    """Tait density at rest at height z (m) in the 1 m of water."""
    b = C0 ** 2 * RHO0 / GAMMA
    return RHO0 * (1 + RHO0 * G * np.maximum(H - z, 0.0) / b) ** (1 / GAMMA)


def run_pysph():
    from pysph.base.kernels import WendlandQuintic
    from pysph.base.nnps import DomainManager
    from pysph.base.utils import get_particle_array_wcsph
    from pysph.solver.application import Application
    from pysph.solver.solver import Solver
    from pysph.sph.basic_equations import ContinuityEquation, XSPHCorrection
    from pysph.sph.equation import Group
    from pysph.sph.integrator import PECIntegrator
    from pysph.sph.integrator_step import WCSPHStep
    from pysph.sph.wc.basic import MomentumEquation, TaitEOS, TaitEOSHGCorrection

    class TowedBox(Application):
        def add_user_options(self, group):
            group.add_argument("--dp", type=float, default=0.025, help="particle spacing (m)")
            group.add_argument("--coefh", type=float, default=1.0, help="h = coefh sqrt(2) dp")
            group.add_argument("--alpha", type=float, default=0.05, help="artificial viscosity")
            group.add_argument("--tend", type=float, default=4.1, help="end time (s)")
            group.add_argument("--model", choices=["wcsph", "edac"], default="wcsph")

        def consume_user_options(self):
            o = self.options
            self.dp, self.h = o.dp, o.coefh * np.sqrt(2) * o.dp
            self.report = list(np.arange(0.5, o.tend + 1e-9, 0.5))
            if o.model == "edac":
                from pysph.sph.wc.edac import EDACScheme
                self.edac = EDACScheme(fluids=["fluid"], solids=["floor", "box"], dim=2, c0=C0, nu=1e-6,
                                       rho0=RHO0, h=self.h, pb=0.0, gy=-G, eps=0.0, alpha=o.alpha,
                                       clamp_p=True)

        def create_domain(self):
            return DomainManager(xmin=0.0, xmax=L, periodic_in_x=True)

        def create_particles(self):
            dp, h = self.dp, self.h
            nx = int(round(L / dp))
            x, z = [a.ravel() for a in np.meshgrid((np.arange(nx) + 0.5) * dp,
                                                     (np.arange(int(round(H / dp))) + 0.5) * dp)]
            keep = ~((x > BX0) & (x < BX1) & (z > BY0))
            x, z = x[keep], z[keep]
            layers = int(np.ceil(2 * h / dp)) + 1
            fx, fz = [a.ravel() for a in np.meshgrid((np.arange(nx) + 0.5) * dp, -(np.arange(layers) + 0.5) * dp)]
            bx, bz = [a.ravel() for a in np.meshgrid(BX0 + (np.arange(int(round((BX1 - BX0) / dp))) + 0.5) * dp,
                                                     BY0 + (np.arange(int(round((BY1 - BY0) / dp))) + 0.5) * dp)]
            m = RHO0 * dp * dp
            fluid = get_particle_array_wcsph(name="fluid", x=x, y=z, h=h, m=m, rho=hydrostatic(z))
            floor = get_particle_array_wcsph(name="floor", x=fx, y=fz, h=h, m=m, rho=hydrostatic(fz))
            box = get_particle_array_wcsph(name="box", x=bx, y=bz, h=h, m=m, rho=hydrostatic(bz))
            if self.options.model == "edac":
                self.edac.setup_properties([fluid, floor, box])
                fluid.p[:] = RHO0 * G * (H - fluid.y)
                for pa in (fluid, floor, box):
                    pa.rho[:] = RHO0
            self.box_x0 = bx.copy()
            return [fluid, floor, box]

        def create_solver(self):
            if self.options.model == "edac":
                from pysph.sph.wc.edac import EDACStep
                integrator = PECIntegrator(fluid=EDACStep())
            else:
                integrator = PECIntegrator(fluid=WCSPHStep())
            return Solver(kernel=WendlandQuintic(dim=2), dim=2, integrator=integrator,
                          dt=0.25 * self.h / C0, tf=self.options.tend, adaptive_timestep=False,
                          pfreq=10 ** 9)

        def create_equations(self):
            if self.options.model == "edac":
                return self.edac.get_equations()
            solids = ["floor", "box"]
            eos = [TaitEOS(dest="fluid", sources=None, rho0=RHO0, c0=C0, gamma=GAMMA)]
            eos += [TaitEOSHGCorrection(dest=s, sources=None, rho0=RHO0, c0=C0, gamma=GAMMA) for s in solids]
            rates = [ContinuityEquation(dest=s, sources=["fluid"]) for s in solids]
            rates += [
                ContinuityEquation(dest="fluid", sources=["fluid"] + solids),
                MomentumEquation(dest="fluid", sources=["fluid"] + solids, c0=C0, alpha=self.options.alpha,
                                 beta=0.0, gy=-G),
                # eps = 0: the particles move with their own velocity (no XSPH).
                XSPHCorrection(dest="fluid", sources=["fluid"], eps=0.0),
            ]
            return [Group(equations=eos, real=False), Group(equations=rates)]

        def post_step(self, solver):
            t = solver.t
            fluid, box = self.particles[0], self.particles[2]
            speed, distance = tow(t)
            box.x[:] = self.box_x0 - distance
            box.u[:] = -speed
            if self.report and t >= self.report[0] - 0.5 * solver.dt:
                self.report.pop(0)
                m, draft = flow_ahead(fluid.x, fluid.y, fluid.u, box.x, box.y, self.dp, H)
                print(line(t, m, draft), flush=True)
                np.savez(f"{self.output_dir}/frame_{t:05.2f}.npz", x=fluid.x, z=fluid.y, u=fluid.u,
                         w=fluid.v, p=fluid.p, bx=box.x, bz=box.y)

    TowedBox().run()


if __name__ == "__main__":
    if "--boomsph" in sys.argv:
        i = sys.argv.index("--boomsph")
        dp = float(sys.argv[sys.argv.index("--dp") + 1]) if "--dp" in sys.argv else 0.025
        measure_boomsph(sys.argv[i + 1], dp)
    else:
        run_pysph()
