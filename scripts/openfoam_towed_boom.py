#!/usr/bin/env python3
"""A mesh-based reference for the load of the tow on a boom (docs/boom.md, "Heave of a towed
boom"; docs/results.md, "What is next", item 4): OpenFOAM's interFoam (volume of fluid, laminar,
water and air) on the flow past one of the booms A-E held at its draft, in the boom's frame,
written as an OpenFOAM case folder by this script.

The boom is the `boom` case's: a float 0.3 x 0.3 m half submerged (its front face at x = 0, the
still level at y = 2.25, the water 2.25 m deep), a skirt 0.04 m thick hanging from the middle
of the float's bottom, 0.75 m of vertical extent, H1 of it vertical and the rest bent 45 degrees
toward the front (B, C: a fold; D, E: an arc, drawn as chords), as docs/boom.md reads Table 1.
The water comes in at the tow speed U from 6 m ahead, the bed moves with it, and it leaves 8 m
astern; heave and pitch are locked, so the vertical force on the boom, against the same boom at
rest (--speed 0, the same mesh), is the load the tow puts on it. The mesh is a graded Cartesian
one with 1 cm cells around the boom and at the surface (--scale multiplies the cell counts); the
boom's cells are taken out of it (topoSet, subsetMesh), so its faces are steps of one cell.

  bash scripts/openfoam-setup.sh                      # Debian's openfoam package
  source /usr/share/openfoam/etc/bashrc
  python3 scripts/openfoam_towed_boom.py --write runs/of-boom-C --type C --speed 0.5
  python3 scripts/openfoam_towed_boom.py --write runs/of-boom-C0 --type C --speed 0 --end 6
  (cd runs/of-boom-C && ./Allrun) > runs/of-boom-C.log      # mesh, fields, interFoam on 2 cores
  python3 scripts/openfoam_towed_boom.py --measure runs/of-boom-C --still runs/of-boom-C0

--ahead CASE [--average 5] [--every 2] prints the water ahead of the boom as boomsph report
does for a boom run ("Water ahead of the boom": the mean x velocity as a share of the tow speed
moving with the boom, by distance ahead of the float's front face and depth below the local
top of the water), from vertical lines sampled every 0.5 s (postProcessing/ahead), over the
last --average seconds, and the top 0.1 m's share in each window over each --every seconds;
--ahead-length L puts the inlet L m ahead of the front face instead of 6 (for long tows, so
that the inlet's fixed inflow does not reach the water ahead of the boom).

--oil heavy|light [--slick-thickness 0.01 --slick-length 2 --slick-gap 0 --surface-cell 0.0025]
lays the boom case's slick ahead of the float (the paper's oils, Newtonian; surface tensions
air-water 0.07, air-oil 0.03, oil-water 0.02 N/m, our choice) and writes a three-phase case
for multiphaseInterFoam, with a band of cells --surface-cell high from four slick thicknesses
(at least 0.1 m) under the still level to 0.05 m over it, 1 cm wide from the slick's far edge
(plus 0.5 m) to the float, and horizontal lines through the
band's cells sampled every 0.5 s (postProcessing/slick); --slick CASE [--every 2] prints the
raft's retention length (from the front face to the far edge of the oil contiguous with it,
columns holding a tenth of the slick's thickness or more, gaps up to 2 cm bridged), its largest
thickness and the share of the laid oil still ahead of the float.

--measure prints the time means of the boom's drag and vertical force over the last --average
seconds (default 5), the tow's vertical load against the boom at rest (over its own last 3 s),
the sinkage that load would give a free boom (the load over rho g times the float's width), and
beside it the simple estimate of docs/boom.md (the drag times the bent part's forward reach
over the wetted depth). --sph RUN --sph-still STILL [--float-size W] reads the same from
boomsph's bodies.csv for runs of the boom case with the heave locked, for instance

  boomsph run boom --set dp=0.04 --set boom.type=C --set boom.speed=0.5 --set boom.heave=locked \
      --set boom.settled_mass=false --set time.settle=0 --set bodies.0.x=locked --set time.end=16 \
      --out runs/held-C-0.5
  (the same with boom.speed=0 and time.end=3: runs/held-C-0)
  python3 scripts/openfoam_towed_boom.py --sph runs/held-C-0.5 --sph-still runs/held-C-0 --float-size 0.32
"""
import argparse
import csv
import math
import os
import sys
import tomllib
from typing import NamedTuple

from openfoam_towed_box import (INTERFOAM_ALPHA_SOLVER, control_dict, mean_force, write, write_fields,
                               write_numerics, write_set_fields)

RHO, G = 1000.0, 9.81
DEPTH = 2.25
FLOAT_SIZE, FLOAT_DRAFT = 0.3, 0.15
SKIRT_HEIGHT, SKIRT_T, ANGLE = 0.75, 0.04, 45.0
H1 = {"A": 0.75, "B": 0.375, "C": 0.5, "D": 0.375, "E": 0.5}
STILL_AVERAGE = 3.0
# Block edges: x from the inlet to the outlet, y from the bed to the top; the middle block of
# each is the 1 cm region around the boom and the surface.
XS = [-6.0, -0.6, 0.7, 8.0]
YS = [0.0, 1.2, 2.45, 2.6]
# The water ahead of the boom (boomsph report's "Water ahead of the boom"): vertical lines of
# samples every 0.25 m from 0.5 m ahead of the float's front face, windows of distance ahead and
# bands of depth below the local top of the water (alpha.water = 0.5), the same as the report's.
AHEAD_WINDOWS = [(0.5, 1.5), (2.0, 3.0), (4.0, 6.0)]
AHEAD_BANDS = [(0.0, 0.1), (0.1, 0.2), (0.2, 0.4), (0.4, 0.6)]
AHEAD_EVERY = 0.5
# The paper's oils (docs/paper.md, section 3.1: density kg/m3, kinematic viscosity m2/s), as
# the boom case's heavy-oil and light-oil (Newtonian), and the surface tensions of the
# three-phase case (N/m; our choice, typical of crude oil: the paper gives none).
OILS = {"heavy": (950.0, 3.0e-2), "light": (850.0, 3.32e-6)}
SIGMA_AIR_WATER, SIGMA_AIR_OIL, SIGMA_OIL_WATER = 0.07, 0.03, 0.02
SLICK_EVERY = 0.5
# fvSolution's entry for multiphaseInterFoam's volume fractions.
MULTIPHASE_ALPHA_SOLVER = '    "alpha.*" { nAlphaSubCycles 4; cAlpha 1; }\n'


class Boom(NamedTuple):
    """A boom of type `kind` (A-E): a square float `float_size` m wide and high at the draft
    FLOAT_DRAFT, its front face at x = 0, and a skirt `skirt_t` m thick (m)."""
    kind: str
    float_size: float = FLOAT_SIZE
    skirt_t: float = SKIRT_T

    def skirt_centreline(self):
        """The skirt's centre line from the middle of the float's bottom downward: a list of
        (x, y) (m)."""
        top = (self.float_size / 2, DEPTH - FLOAT_DRAFT)
        h1 = H1[self.kind]
        h2 = SKIRT_HEIGHT - h1
        kink = (top[0], top[1] - h1)
        pts = [top, kink]
        a = math.radians(ANGLE)
        if self.kind in ("B", "C"):
            pts.append((kink[0] - h2 * math.tan(a), kink[1] - h2))
        elif self.kind in ("D", "E"):
            r = h2 / math.sin(a)
            for i in range(1, 16):
                th = a * i / 15
                pts.append((kink[0] - r * (1 - math.cos(th)), kink[1] - r * math.sin(th)))
        return pts

    def forward_reach(self):
        """How far the skirt's foot reaches ahead of its vertical part (m)."""
        pts = self.skirt_centreline()
        return pts[1][0] - min(x for x, _ in pts)

    def write_type(self, case):
        """The boom-type file that --measure reads the boom back from."""
        with open(os.path.join(case, "boom-type"), "w") as f:
            f.write(f"{self.kind} {self.float_size} {self.skirt_t}\n")

    @staticmethod
    def read_type(case):
        if not os.path.isfile(os.path.join(case, "boom-type")):
            sys.exit(f"{case}: not a case written by this script (no boom-type file)")
        with open(os.path.join(case, "boom-type")) as f:
            kind, size, thickness = f.read().split()
        return Boom(kind, float(size), float(thickness))


def topo_set(boom):
    """topoSet actions: the cells inside the float and along each piece of the skirt, then the
    rest (the fluid), which subsetMesh keeps."""
    w, t = boom.float_size, boom.skirt_t
    acts = [f"""    {{ name boomCells; type cellSet; action new; source boxToCell;
      box (0 {DEPTH - FLOAT_DRAFT} -1) ({w} {DEPTH - FLOAT_DRAFT + w} 2); }}"""]
    pts = boom.skirt_centreline()
    for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
        length = math.hypot(x1 - x0, y1 - y0)
        ux, uy = (x1 - x0) / length, (y1 - y0) / length
        nx, ny = -uy, ux
        # Each piece reaches half a thickness past its ends, so that the pieces overlap at a bend.
        ox = x0 - 0.5 * t * (nx + ux)
        oy = y0 - 0.5 * t * (ny + uy)
        ix, iy = ux * (length + t), uy * (length + t)
        jx, jy = nx * t, ny * t
        acts.append(f"""    {{ name boomCells; type cellSet; action add; source rotatedBoxToCell;
      origin ({ox:.6f} {oy:.6f} -1); i ({ix:.6f} {iy:.6f} 0); j ({jx:.6f} {jy:.6f} 0); k (0 0 3); }}""")
    acts.append("""    { name fluid; type cellSet; action new; source cellToCell; set boomCells; }
    { name fluid; type cellSet; action invert; }""")
    return "actions\n(\n" + "\n".join(acts) + "\n);\n"


def mesh_blocks(ahead, slick=None):
    """The mesh's blocks along x and y: lists of (start, end, cells, grading). 1 cm cells over
    x -0.6..0.7 and y 1.2..2.45 (the boom and the surface), coarser toward the inlet (`ahead`
    m ahead of the front face, its block's cells in proportion: 100 over the default 6 m), the
    outlet and the bed. With a slick (its SlickSpec) the surface's band (SlickSpec.band) has
    cells SlickSpec.cell high and x from SlickSpec.reach to -0.6 1 cm cells, so that a slick of a
    centimetre is several cells thick."""
    if slick is None:
        n_in = round(100 * (ahead + XS[1]) / (XS[1] - XS[0]))
        xb = [(-ahead, XS[1], n_in, 1.0 / 10.0), (XS[1], XS[2], 130, 1.0), (XS[2], XS[3], 110, 10.0)]
        yb = [(YS[0], YS[1], 40, 1.0 / 8.0), (YS[1], YS[2], 125, 1.0), (YS[2], YS[3], 10, 3.0)]
        return xb, yb
    reach, (lo, hi) = slick.reach(), slick.band()
    n_in = round(100 * (ahead - reach) / (XS[1] - XS[0]))
    xb = [(-ahead, -reach, max(n_in, 10), 1.0 / 10.0), (-reach, XS[1], round((reach + XS[1]) / 0.01), 1.0),
          (XS[1], XS[2], 130, 1.0), (XS[2], XS[3], 110, 10.0)]
    yb = [(YS[0], YS[1], 40, 1.0 / 8.0), (YS[1], lo, round((lo - YS[1]) / 0.01), 1.0),
          (lo, hi, len(slick.rows()), 1.0), (hi, YS[2], round((YS[2] - hi) / 0.01), 1.0), (YS[2], YS[3], 10, 3.0)]
    return xb, yb


def block_mesh(scale, ahead=-XS[0], slick=None):
    """blockMeshDict for the blocks of mesh_blocks, graded; `scale` multiplies every count."""
    xb, yb = mesh_blocks(ahead, slick)
    xs = [b[0] for b in xb] + [xb[-1][1]]
    ys = [b[0] for b in yb] + [yb[-1][1]]
    nxv, nyv = len(xs), len(ys)
    verts = [(x, y, z) for z in (0.0, 1.0) for y in ys for x in xs]
    layer = nxv * nyv
    vid = lambda i, j, k: k * layer + j * nxv + i
    nx = [round(b[2] * scale) for b in xb]
    gx = [b[3] for b in xb]
    ny = [round(b[2] * scale) for b in yb]
    gy = [b[3] for b in yb]
    blocks = []
    front_back = []
    for j in range(len(yb)):
        for i in range(len(xb)):
            v = [vid(i, j, 0), vid(i + 1, j, 0), vid(i + 1, j + 1, 0), vid(i, j + 1, 0),
                 vid(i, j, 1), vid(i + 1, j, 1), vid(i + 1, j + 1, 1), vid(i, j + 1, 1)]
            blocks.append(f"    hex ({' '.join(map(str, v))}) ({nx[i]} {ny[j]} 1) "
                          f"simpleGrading ({gx[i]} {gy[j]} 1)")
            front_back.append(f"({vid(i, j, 0)} {vid(i, j + 1, 0)} {vid(i + 1, j + 1, 0)} {vid(i + 1, j, 0)})")
            front_back.append(f"({vid(i, j, 1)} {vid(i + 1, j, 1)} {vid(i + 1, j + 1, 1)} {vid(i, j + 1, 1)})")

    def quad(a, b):
        return f"({a} {b} {b + layer} {a + layer})"

    def patch(name, kind, faces):
        return f"    {name}\n    {{\n        type {kind};\n        faces\n        (\n" + \
               "".join(f"            {f}\n" for f in faces) + "        );\n    }\n"

    top, right = len(yb), len(xb)
    body = "convertToMeters 1;\n\nvertices\n(\n" + "".join(f"    ({x} {y} {z})\n" for x, y, z in verts) + ");\n\n"
    body += "blocks\n(\n" + "\n".join(blocks) + "\n);\n\nedges ();\n\nboundary\n(\n"
    body += patch("inlet", "patch", [quad(vid(0, j + 1, 0), vid(0, j, 0)) for j in range(top)])
    body += patch("outlet", "patch", [quad(vid(right, j, 0), vid(right, j + 1, 0)) for j in range(top)])
    body += patch("bottom", "wall", [quad(vid(i, 0, 0), vid(i + 1, 0, 0)) for i in range(right)])
    body += patch("atmosphere", "patch", [quad(vid(i + 1, top, 0), vid(i, top, 0)) for i in range(right)])
    body += patch("boom", "wall", [])  # filled by subsetMesh with the faces the boom's cells leave
    body += patch("frontAndBack", "empty", front_back)
    body += ");\n"
    return body


def ahead_lines(ahead):
    """(name, distance ahead of the front face) of the sampled lines, every 0.25 m from 0.5 m
    to 0.5 m short of the inlet."""
    n = int(round((ahead - 1.0) / 0.25))
    return [(f"a{i}", 0.5 + 0.25 * i) for i in range(n + 1)]


class SlickSpec(NamedTuple):
    """A slick of `oil` (a key of OILS) `thickness` m thick and `length` m long, its rear edge
    `gap` m ahead of the float's front face, floating at rest in hydrostatic balance; the
    surface's band of the mesh has cells `cell` m high."""
    oil: str
    thickness: float = 0.01
    length: float = 2.0
    gap: float = 0.0
    cell: float = 0.0025

    def reach(self):
        """How far ahead of the front face the fine surface band and the sampled slick lines
        reach (m): the slick's far edge and half a metre more."""
        return self.gap + self.length + 0.5

    def band(self):
        """The fine surface band's bottom and top (m): from four thicknesses (at least 0.1 m)
        under the still level to 0.05 m over it, room for the raft's head."""
        return round(DEPTH - max(0.1, 4 * self.thickness), 6), DEPTH + 0.05

    def cell_height(self):
        """The band's cells' height (m): `cell`, rounded so that a whole number fill the band."""
        lo, hi = self.band()
        return (hi - lo) / round((hi - lo) / self.cell)

    def rows(self):
        """(name, height) of the horizontal lines through the band's cell centres."""
        lo, hi = self.band()
        dz = self.cell_height()
        return [(f"s{k}", lo + (k + 0.5) * dz) for k in range(round((hi - lo) / dz))]


def write_slick(case, slick):
    """The three-phase parts of a case with a slick (multiphaseInterFoam): water, oil and air,
    the oil's and the air's volume fractions, and the slick in setFieldsDict."""
    rho_o, nu_o = OILS[slick.oil]
    write(case, "constant/transportProperties", "dictionary", "transportProperties", f"""
phases
(
    water {{ transportModel Newtonian; nu 1e-06; rho 1000; }}
    oil {{ transportModel Newtonian; nu {nu_o}; rho {rho_o}; }}
    air {{ transportModel Newtonian; nu 1.48e-05; rho 1; }}
);
sigmas
(
    (air water) {SIGMA_AIR_WATER}
    (air oil) {SIGMA_AIR_OIL}
    (water oil) {SIGMA_OIL_WATER}
);
""")
    # The oil floats in hydrostatic balance: the part of its thickness rho_o / rho_w under the
    # still level.
    below = slick.thickness * rho_o / RHO
    x0, x1 = -(slick.gap + slick.length), -slick.gap
    write(case, "system/setFieldsDict", "dictionary", "setFieldsDict", f"""
defaultFieldValues (volScalarFieldValue alpha.water 0 volScalarFieldValue alpha.oil 0 volScalarFieldValue alpha.air 1);
regions
(
    boxToCell {{ box (-99 -99 -99) (99 {DEPTH} 99);
        fieldValues (volScalarFieldValue alpha.water 1 volScalarFieldValue alpha.air 0); }}
    boxToFace {{ box (-99 -99 -99) (99 {DEPTH} 99);
        fieldValues (volScalarFieldValue alpha.water 1 volScalarFieldValue alpha.air 0); }}
    boxToCell {{ box ({x0} {DEPTH - below} -99) ({x1} {DEPTH - below + slick.thickness} 99);
        fieldValues (volScalarFieldValue alpha.oil 1 volScalarFieldValue alpha.water 0 volScalarFieldValue alpha.air 0); }}
);
""")
    for name, inlet, atmosphere, outlet in (
            ("oil", "fixedValue; value uniform 0", "inletOutlet; inletValue uniform 0; value uniform 0",
             "inletOutlet; inletValue uniform 0; value uniform 0"),
            ("air", "fixedValue; value uniform 1", "inletOutlet; inletValue uniform 1; value uniform 1",
             "zeroGradient")):
        write(case, f"0.orig/alpha.{name}", "volScalarField", f"alpha.{name}", f"""
dimensions [0 0 0 0 0 0 0];
internalField uniform 0;
boundaryField
{{
    inlet {{ type {inlet}; }}
    outlet {{ type {outlet}; }}
    bottom {{ type zeroGradient; }}
    atmosphere {{ type {atmosphere}; }}
    boom {{ type zeroGradient; }}
    frontAndBack {{ type empty; }}
}}
""")
    write(case, "0.orig/alphas", "volScalarField", "alphas", """
dimensions [0 0 0 0 0 0 0];
internalField uniform 0;
boundaryField
{
    inlet { type zeroGradient; }
    outlet { type zeroGradient; }
    bottom { type zeroGradient; }
    atmosphere { type zeroGradient; }
    boom { type zeroGradient; }
    frontAndBack { type empty; }
}
""")
    with open(os.path.join(case, "slick"), "w") as f:
        f.write(f"{slick.oil} {slick.thickness} {slick.length} {slick.gap} {slick.cell}\n")


def read_slick(case):
    path = os.path.join(case, "slick")
    if not os.path.isfile(path):
        sys.exit(f"{case}: not a case with a slick written by this script (no slick file)")
    oil, *rest = open(path).read().split()
    return SlickSpec(oil, *map(float, rest))


def write_case(case, boom, speed, end_time, scale, ahead, slick=None):
    os.makedirs(case, exist_ok=True)
    solver = "interFoam" if slick is None else "multiphaseInterFoam"
    write(case, "system/blockMeshDict", "dictionary", "blockMeshDict", block_mesh(scale, ahead, slick))
    lines = "".join(f"            {name} {{ type uniform; axis y; start ({-x} 1.4 0.5); end ({-x} {YS[2]} 0.5); "
                    f"nPoints 211; }}\n" for name, x in ahead_lines(ahead))
    slick_lines = "" if slick is None else f"""
    slick
    {{
        type sets;
        libs ("libsampling.so");
        writeControl adjustableRunTime;
        writeInterval {SLICK_EVERY};
        interpolationScheme cell;
        setFormat raw;
        fields (alpha.oil);
        sets
        (
""" + "".join(f"            {name} {{ type uniform; axis x; start ({-slick.reach()} {y:.6f} 0.5); end (-0.005 {y:.6f} 0.5); "
              f"nPoints {round((slick.reach() - 0.005) / 0.01) + 1}; }}\n" for name, y in slick.rows()) + """        );
    }"""
    write(case, "system/topoSetDict", "dictionary", "topoSetDict", topo_set(boom))
    write(case, "system/controlDict", "dictionary", "controlDict", control_dict(end_time, 2, solver) + f"""functions
{{
    forces
    {{
        type forces;
        libs ("libforces.so");
        writeControl timeStep;
        writeInterval 1;
        patches (boom);
        rho rho;
        CofR ({boom.float_size / 2} {DEPTH} 0.5);
    }}
    ahead
    {{
        type sets;
        libs ("libsampling.so");
        writeControl adjustableRunTime;
        writeInterval {AHEAD_EVERY};
        interpolationScheme cellPoint;
        setFormat raw;
        fields (U alpha.water);
        sets
        (
{lines}        );
    }}{slick_lines}
}}
""")
    write_numerics(case, INTERFOAM_ALPHA_SOLVER if slick is None else MULTIPHASE_ALPHA_SOLVER)
    write_set_fields(case, DEPTH)
    write(case, "constant/turbulenceProperties", "dictionary", "turbulenceProperties",
          "simulationType laminar;\n")
    # The fields go to 0.orig; Allrun copies them to 0 once the boom's cells are out of the mesh.
    write_fields(case, speed, "boom", "0.orig")
    if slick is not None:
        write_slick(case, slick)
    allrun = os.path.join(case, "Allrun")
    with open(allrun, "w") as f:
        f.write("#!/bin/sh\nset -e\ncd \"$(dirname \"$0\")\"\n"
                "blockMesh\ntopoSet\nsubsetMesh -overwrite fluid -patch boom\n"
                "rm -rf 0 && cp -r 0.orig 0\nsetFields\ncheckMesh\n"
                f"decomposePar -force\nmpirun --allow-run-as-root -np 2 {solver} -parallel\n"
                "reconstructPar -latestTime\n")
    os.chmod(allrun, 0o755)
    boom.write_type(case)
    print(f"wrote {case}: boom {boom.kind} (float {boom.float_size} m, skirt {boom.skirt_t} m thick, "
          f"H1 = {H1[boom.kind]} m, forward reach {boom.forward_reach():.3f} m), "
          f"tow speed {speed} m/s, {end_time} s, mesh scale {scale}")


def measure(case, still, average):
    boom = Boom.read_type(case)
    fy, t_end = mean_force(case, average)
    fx, _ = mean_force(case, average, column=1)
    print(f"{case}: boom {boom.kind}, mean over {t_end - average:.1f}-{t_end:.1f} s: drag {fx:.1f} N/m, "
          f"vertical force {fy:.1f} N/m")
    if still:
        f0, t0 = mean_force(still, STILL_AVERAGE)
        load = f0 - fy
        sink = load / (RHO * G * boom.float_size)
        wetted = FLOAT_DRAFT + SKIRT_HEIGHT
        reach = boom.forward_reach()
        estimate = fx * reach / wetted
        print(f"{still}: vertical force at rest {f0:.1f} N/m (mean over {t0 - STILL_AVERAGE:.1f}-{t0:.1f} s)")
        print(f"the tow's vertical load: {load:+.1f} N/m (+ is down), a sinkage of {sink * 1000:+.1f} mm for a free boom "
              f"(load / (rho g {boom.float_size} m)); the estimate drag x reach / depth = {fx:.1f} x {reach:.3f} / "
              f"{wetted:.2f} = {estimate:+.1f} N/m ({estimate / (RHO * G * boom.float_size) * 1000:+.1f} mm)")


def case_speed(case):
    """The inflow speed U (m/s) of a case written by this script, from its 0.orig/U."""
    for line in open(os.path.join(case, "0.orig", "U")):
        if line.strip().startswith("internalField"):
            return float(line.split("(")[1].split()[0])
    sys.exit(f"{case}: no internalField in 0.orig/U")


def water_ahead(case, t0, t1):
    """The water's mean x velocity ahead of the boom as a share of the tow speed moving with
    the boom (1 - u/U in the boom's frame; 0 for water standing still, as boomsph report gives
    it), in AHEAD_WINDOWS x AHEAD_BANDS, over the samples from t0 to t1 (s): a dict
    (window, band) -> share, and the number of sample times used."""
    speed = case_speed(case)
    base = os.path.join(case, "postProcessing", "ahead")
    if not os.path.isdir(base):
        sys.exit(f"{case}: no postProcessing/ahead (a case written before the sampled lines, or not run)")
    acc = {}
    used = 0
    for t in sorted(os.listdir(base), key=float):
        if not t0 - 1e-9 <= float(t) <= t1 + 1e-9:
            continue
        used += 1
        for name in sorted(f[:-5] for f in os.listdir(os.path.join(base, t)) if f.endswith("_U.xy")):
            ahead = 0.5 + 0.25 * int(name[1:])
            u_rows = [list(map(float, line.split())) for line in open(os.path.join(base, t, name + "_U.xy"))]
            a_rows = [list(map(float, line.split()))
                      for line in open(os.path.join(base, t, name + "_alpha.water.xy"))]
            # The local top of the water: the highest crossing of alpha.water = 0.5.
            top = None
            for (y0, a0), (y1, a1) in zip(a_rows, a_rows[1:]):
                if a0 >= 0.5 > a1:
                    top = y0 + (a0 - 0.5) / (a0 - a1) * (y1 - y0)
            if top is None:
                continue
            for w in AHEAD_WINDOWS:
                if not w[0] <= ahead <= w[1]:
                    continue
                for b in AHEAD_BANDS:
                    us = [u for y, u, *_ in u_rows if top - b[1] <= y < top - b[0]]
                    if us:
                        acc.setdefault((w, b), []).append(sum(us) / len(us))
    return {k: 1.0 - sum(v) / len(v) / speed for k, v in acc.items()}, used


def measure_ahead(case, average, every):
    """Print the water ahead of the boom over the run's last `average` seconds, as boomsph
    report's table, and the top band's share in each window over each `every` seconds."""
    base = os.path.join(case, "postProcessing", "ahead")
    if not os.path.isdir(base):
        sys.exit(f"{case}: no postProcessing/ahead (a case written before the sampled lines, or not run)")
    t_end = max(float(t) for t in os.listdir(base))
    shares, used = water_ahead(case, t_end - average, t_end)
    print(f"{case}: the water's mean x velocity ahead of the boom as a share of the tow speed "
          f"({case_speed(case)} m/s) moving with the boom (0: standing still), {used} sample times "
          f"from {t_end - average:g} to {t_end:g} s, by distance ahead of the float's front face and "
          f"depth below the local top of the water")
    print("| depth | " + " | ".join(f"{a:g}-{b:g} m ahead" for a, b in AHEAD_WINDOWS) + " |")
    print("| --- |" + " --- |" * len(AHEAD_WINDOWS))
    for b in AHEAD_BANDS:
        cells = [f"{100 * shares[(w, b)]:+.0f}%" if (w, b) in shares else "-" for w in AHEAD_WINDOWS]
        print(f"| {b[0]:g}-{b[1]:g} m | " + " | ".join(cells) + " |")
    print(f"the top {AHEAD_BANDS[0][1]:g} m over time:")
    t = 0.0
    while t < t_end - 1e-9:
        s, n = water_ahead(case, t + 1e-6, t + every)
        if n:
            cells = [f"{100 * s[(w, AHEAD_BANDS[0])]:+.0f}%" if (w, AHEAD_BANDS[0]) in s else "-"
                     for w in AHEAD_WINDOWS]
            print(f"  {t:g}-{t + every:g} s: " + ", ".join(f"{a:g}-{b:g} m {c}" for (a, b), c in zip(AHEAD_WINDOWS, cells)))
        t += every


def slick_profiles(case):
    """{time: [(distance ahead of the front face, oil thickness)]} from the sampled slick lines:
    the thickness the column of band cells holds, sum of alpha.oil times the cell height (m)."""
    spec = read_slick(case)
    base = os.path.join(case, "postProcessing", "slick")
    if not os.path.isdir(base):
        sys.exit(f"{case}: no postProcessing/slick (not run yet)")
    dz = spec.cell_height()
    out = {}
    for t in sorted(os.listdir(base), key=float):
        cols = {}
        for name, _ in spec.rows():
            path = os.path.join(base, t, f"{name}_alpha.oil.xy")
            if not os.path.exists(path):
                continue
            for line in open(path):
                x, a = map(float, line.split()[:2])
                key = round(-x, 4)
                cols[key] = cols.get(key, 0.0) + max(a, 0.0) * dz
        out[float(t)] = sorted(cols.items())
    return out


def retention(profile, floor):
    """The retention length (m) of a thickness profile (distance ahead, thickness; nearest the
    face first): from the face to the far edge of the oil contiguous with it, the columns
    holding at least `floor` m, gaps of up to 2 cm bridged; and the largest thickness and its
    distance ahead."""
    edge = 0.0
    last = None
    for d, h in profile:
        if h >= floor:
            if last is not None and d - last > 0.02 + 1e-9:
                break
            if last is None and d > 0.05:
                break  # nothing against the face
            edge, last = d, d
    thick = max(profile, key=lambda p: p[1]) if profile else (0.0, 0.0)
    return edge, thick


def measure_slick(case, every):
    """Print the slick's retention length, largest thickness and the oil still ahead of the
    boom (a share of the slick as laid) at each sampled time, every `every` seconds."""
    spec = read_slick(case)
    laid = spec.thickness * spec.length
    floor = 0.1 * spec.thickness
    print(f"{case}: {spec.oil} oil, {spec.thickness} m x {spec.length} m laid {spec.gap} m ahead of the float; "
          f"retention length from the front face to the far edge of the oil contiguous with it "
          f"(columns of at least {floor * 1000:.1f} mm)")
    print("| time (s) | retention length (m) | largest thickness (m) | at (m ahead) | oil ahead of the float |")
    print("| --- | --- | --- | --- | --- |")
    next_t = 0.0
    for t, prof in slick_profiles(case).items():
        if t + 1e-9 < next_t:
            continue
        next_t = t + every
        edge, (at, h) = retention(prof, floor)
        dx = (prof[-1][0] - prof[0][0]) / (len(prof) - 1)  # the sampled columns' spacing, about 1 cm
        vol = sum(hh for _, hh in prof) * dx
        print(f"| {t:g} | {edge:.3f} | {h:.4f} | {at:.2f} | {100 * vol / laid:.0f}% |")


def sph_mean(run, column, t0, t1):
    """Time mean of a column of a boomsph run's bodies.csv over t0..t1 (s)."""
    path = os.path.join(run, "bodies.csv")
    if not os.path.isfile(path):
        sys.exit(f"{run}: no bodies.csv (not a boomsph run folder)")
    rows = [(float(r["time_s"]), float(r[column])) for r in csv.DictReader(open(path))]
    sel = [(t, f) for t, f in rows if t0 <= t <= t1]
    if len(sel) < 2:
        sys.exit(f"{run}: fewer than two outputs between {t0} and {t1} s (it ends at {rows[-1][0]:.2f} s)")
    area = sum(0.5 * (f0 + f1) * (u1 - u0) for (u0, f0), (u1, f1) in zip(sel, sel[1:]))
    return area / (sel[-1][0] - sel[0][0])


def measure_sph(run, still, start, end, float_w):
    """The same quantities from a boomsph run of the `boom` case with the heave locked (the
    boom's fluid force in bodies.csv) and its twin at rest (over its last 1.5 s)."""
    fx = sph_mean(run, "boom.fx_N_per_m", start, end)
    fy = sph_mean(run, "boom.fz_N_per_m", start, end)
    with open(os.path.join(run, "case.toml"), "rb") as f:
        kind = tomllib.load(f)["boom"]["type"]
    print(f"{run}: boom {kind}, mean over {start}-{end} s: drag {fx:.1f} N/m, vertical force {fy:.1f} N/m")
    if still:
        t_end = float(list(csv.DictReader(open(os.path.join(still, "bodies.csv"))))[-1]["time_s"])
        f0 = sph_mean(still, "boom.fz_N_per_m", t_end - 1.5, t_end)
        load = f0 - fy
        print(f"{still}: vertical force at rest {f0:.1f} N/m (mean over {t_end - 1.5:.1f}-{t_end:.1f} s)")
        print(f"the tow's vertical load: {load:+.1f} N/m (+ is down), a sinkage of "
              f"{load / (RHO * G * float_w) * 1000:+.1f} mm for a free boom (load / (rho g {float_w} m)); "
              f"the estimate drag x reach / depth = {fx * Boom(kind).forward_reach() / (FLOAT_DRAFT + SKIRT_HEIGHT):+.1f} N/m")


if __name__ == "__main__":
    cli = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    cli.add_argument("--write", metavar="CASE")
    cli.add_argument("--type", choices=sorted(H1), default="C")
    cli.add_argument("--speed", type=float, default=0.5)
    cli.add_argument("--end", type=float, default=15.0)
    cli.add_argument("--scale", type=float, default=1.0, help="cell counts times this (mesh study)")
    cli.add_argument("--ahead-length", type=float, default=-XS[0],
                     help="the inlet's distance ahead of the float's front face (m)")
    cli.add_argument("--oil", choices=sorted(OILS),
                     help="a slick of this oil ahead of the boom: water, oil and air (multiphaseInterFoam)")
    cli.add_argument("--slick-thickness", type=float, default=0.01, help="m")
    cli.add_argument("--slick-length", type=float, default=2.0, help="m")
    cli.add_argument("--slick-gap", type=float, default=0.0, help="from the float's front face to the slick (m)")
    cli.add_argument("--surface-cell", type=float, default=0.0025,
                     help="the cells' height in the surface band with a slick (m)")
    cli.add_argument("--slick", metavar="CASE", help="the slick's retention length over time in a case with --oil")
    cli.add_argument("--measure", metavar="CASE")
    cli.add_argument("--still", metavar="CASE")
    cli.add_argument("--average", type=float, default=5.0)
    cli.add_argument("--ahead", metavar="CASE",
                     help="the water ahead of the boom in a case run since the sampled lines (postProcessing/ahead)")
    cli.add_argument("--every", type=float, default=2.0, help="--ahead's time series interval (s)")
    cli.add_argument("--sph", metavar="RUN", help="a boomsph run of the boom case with boom.heave = locked")
    cli.add_argument("--sph-still", metavar="RUN", help="its twin with boom.speed = 0")
    cli.add_argument("--window", type=float, nargs=2, default=(6.0, 10.0), metavar=("FROM", "TO"),
                     help="the boomsph run's averaging window (s)")
    cli.add_argument("--float-size", type=float, default=FLOAT_SIZE,
                     help="the float's width and height (m; 0.32 is the float of the boom case at dp = 0.04 m; "
                          "its draft stays 0.15 m)")
    cli.add_argument("--skirt-thickness", type=float, default=SKIRT_T,
                     help="the skirt's thickness (m; 0.08 at dp = 0.04 m, where the skirt is two rows of particles)")
    a = cli.parse_args()
    if a.write:
        # The float is square (the draft stays 0.15 m, as the boom case keeps it).
        boom = Boom(a.type, a.float_size, a.skirt_thickness)
        slick = None
        if a.oil:
            slick = SlickSpec(a.oil, a.slick_thickness, a.slick_length, a.slick_gap, a.surface_cell)
        write_case(a.write, boom, a.speed, a.end, a.scale, a.ahead_length, slick)
    elif a.measure:
        measure(a.measure, a.still, a.average)
    elif a.slick:
        measure_slick(a.slick, a.every)
    elif a.ahead:
        measure_ahead(a.ahead, a.average, a.every)
    elif a.sph:
        measure_sph(a.sph, a.sph_still, a.window[0], a.window[1], a.float_size)
    else:
        cli.print_help()
        sys.exit(2)
