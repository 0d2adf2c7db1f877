#!/usr/bin/env python3
"""The dam-break surge front of another SPH code against the experiments of issue 2
(docs/validation.md, section 3, "Another SPH code leads the experiments by as much").

PySPH's own 2D dam-break example (examples/dam_break_2d.py, written by PySPH's developers: a
column 1 m wide and 2 m high against the wall of a tank 4 m wide, the proportions of boomsph's
`dam-break` case; classic weakly-compressible SPH with their defaults: dx = 0.03 m = a/33,
h = 1.3 dx, artificial viscosity alpha 0.1, XSPH, c0 = 10 sqrt(2 g H)) is run as PySPH ships
it; this script reads its particle files and prints the front (the largest x of a fluid
particle plus dx/2, as boomsph's front gauge) as z/a against T = t sqrt(2 g / a), interpolated
at the experimental points of Martin & Moyce 1952 and Koshizuka & Oka 1996 over issue 2's
window T = 0.8-2.7 (the files in ../shared/data/), with the difference in percent.

  bash scripts/pysph-setup.sh
  .venv-pysph/bin/pysph run dam_break_2d --tf 0.65 -d runs/pysph-dam-break   # 5-10 min, one core
  .venv-pysph/bin/python scripts/pysph_dam_break_front.py runs/pysph-dam-break [--dx DX] [--data DIR]

--dx is the spacing the example ran with (its --dx; 0.03 m by default), --data the folder of
the experiments' CSV files (../shared/data beside the repository by default).
"""
import argparse
import os
import sys

import numpy as np
from pysph.solver.utils import get_files, iter_output

A, G = 1.0, 9.81


def experiment(path):
    """(T, z/a) pairs of one of the reference CSV files (comment lines start with #)."""
    rows = [line.split(",") for line in open(path) if line.strip() and not line.startswith("#")]
    return [(float(t), float(z)) for t, z in rows[1:]]


def main(out, dx, data):
    files = get_files(out)
    if not files:
        sys.exit(f"{out}: no PySPH particle files (run `pysph run dam_break_2d -d {out}` first)")
    times, fronts = [], []
    for solver_data, fluid in iter_output(files, "fluid"):
        times.append(solver_data["t"] * np.sqrt(2 * G / A))
        fronts.append((fluid.get("x").max() + dx / 2) / A)
    order = np.argsort(times)
    times, fronts = np.asarray(times)[order], np.asarray(fronts)[order]
    print(f"PySPH dam_break_2d in {out}: {len(times)} files to T = {times[-1]:.2f}")
    worst = 0.0
    for name, f in [("Martin & Moyce 1952", "dam_break_martin_moyce_1952.csv"),
                    ("Koshizuka & Oka 1996", "dam_break_koshizuka_oka_1996.csv")]:
        for t, z in experiment(os.path.join(data, f)):
            if 0.8 <= t <= 2.7 and t <= times[-1]:
                zm = np.interp(t, times, fronts)
                worst = max(worst, abs(zm / z - 1))
                print(f"{name}: T {t:.3f}  experiment {z:.3f}  PySPH {zm:.3f}  ({(zm / z - 1) * 100:+.1f}%)")
    print(f"largest difference {worst * 100:.1f}% (issue 2's tolerance 7%)")


if __name__ == "__main__":
    here = os.path.dirname(os.path.abspath(__file__))
    cli = argparse.ArgumentParser(description="PySPH's dam-break front against the experiments")
    cli.add_argument("out", help="the output folder of `pysph run dam_break_2d`")
    cli.add_argument("--dx", type=float, default=0.03, help="the example's particle spacing (m)")
    cli.add_argument("--data", default=os.path.join(here, "..", "..", "shared", "data"))
    args = cli.parse_args()
    main(args.out, args.dx, args.data)
