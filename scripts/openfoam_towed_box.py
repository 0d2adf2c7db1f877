#!/usr/bin/env python3
"""A mesh-based reference for the towed box of docs/validation.md, section 14 ("A mesh-based
solver's towed box"): OpenFOAM's interFoam (volume of fluid, laminar, water and air) on the
box's flow in its own frame, written as an OpenFOAM case folder by this script.

The box 0.3 x 0.2 m is held at its 0.1 m draft in 1 m of water (heave and pitch locked: the
vertical force on it gives the squat); in the box's frame the water comes in at the tow speed
U from 4 m ahead (x = -4; the front face at x = 0, the keel at y = 0.9, the still level at
y = 1), the bed moves with the water, and it leaves 5.7 m astern. --speed 0 gives the box at
rest in the same mesh. The case writes the force on the box every step
(postProcessing/forces) and the velocity and water fraction on three vertical lines 2, 2.5 and
3 drafts ahead of the face (postProcessing/ahead), which --measure CASE reads:

  bash scripts/openfoam-setup.sh                             # Debian's openfoam package
  source /usr/share/openfoam/etc/bashrc
  python3 scripts/openfoam_towed_box.py --write runs/of-tow --speed 0.3
  python3 scripts/openfoam_towed_box.py --write runs/of-still --speed 0 --end 10
  (cd runs/of-tow && blockMesh && setFields && interFoam) > runs/of-tow.log   # ~10-15 min
  (cd runs/of-still && blockMesh && setFields && interFoam) > runs/of-still.log
  python3 scripts/openfoam_towed_box.py --measure runs/of-tow --still runs/of-still --average 10

A case runs on two cores with (cd CASE && decomposePar && mpirun -np 2 interFoam -parallel);
the finest mesh of the check (--scale 1.5 --end 10) took 17 min so.
--scale 0.67 gives the coarser mesh of the mesh check, --freeboard 0.03 a box 3 cm above the
water instead of 10 (less air held up ahead of it), --turbulence the k-omega SST model instead
of laminar flow; each of the first two needs its own still twin.

--measure prints the vertical force's time mean over the last --average seconds (default 5), the
squat it means against the still box's mean over its own last 5 s (the force lost over rho g
times the box's width), and the flux lost over the draft two to three drafts ahead of the
face, the integral of 1 - u/U from the still level to the keel's depth, as boomsph's validate_bodies::flow_ahead measures it.
"""
import argparse
import os
import sys

RHO, G, B, DRAFT = 1000.0, 9.81, 0.3, 0.1
X0, XA, XB, X1 = -4.0, 0.0, 0.3, 6.0
Y0, YA, YB, Y1 = 0.0, 0.9, 1.1, 1.3
LEVEL = 1.0
STILL_AVERAGE = 5.0

HEADER = """FoamFile
{{
    version     2.0;
    format      ascii;
    class       {cls};
    object      {obj};
}}
"""


def write(case, rel, cls, obj, body):
    path = os.path.join(case, rel)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(HEADER.format(cls=cls, obj=obj) + body)


def block_mesh(scale, freeboard):
    """A structured mesh of eight blocks around the box: at scale 1, 4-6 mm cells at the box,
    the surface and its wake, coarsening to 6-8 cm at the inlet and outlet; `scale` multiplies
    every block's cell counts (0.67: cells 1.5 times larger)."""
    top = round(LEVEL + freeboard, 6)
    xs, ys = [X0, XA, XB, X1], [Y0, YA, top, round(top + Y1 - YB, 6)]
    verts = [(x, y, z) for z in (0.0, 1.0) for y in ys for x in xs]
    vid = lambda i, j, k: k * 16 + j * 4 + i
    nx = [round(n * scale) for n in (150, 60, 150)]
    gx = [1.0 / 20.0, 1.0, 20.0]
    ny = [round(n * scale) for n in (60, 250 * (top - YA), 25)]
    gy = [1.0 / 8.0, 1.0, 5.0]
    blocks = []
    for j in range(3):
        for i in range(3):
            if (i, j) == (1, 1):
                continue
            v = [vid(i, j, 0), vid(i + 1, j, 0), vid(i + 1, j + 1, 0), vid(i, j + 1, 0),
                 vid(i, j, 1), vid(i + 1, j, 1), vid(i + 1, j + 1, 1), vid(i, j + 1, 1)]
            blocks.append(f"    hex ({' '.join(map(str, v))}) ({nx[i]} {ny[j]} 1) "
                          f"simpleGrading ({gx[i]} {gy[j]} 1)")

    def quad(a, b):
        # a face between in-plane vertices a and b, extruded in z
        return f"({a} {b} {b + 16} {a + 16})"

    inlet = [quad(vid(0, j + 1, 0), vid(0, j, 0)) for j in range(3)]
    outlet = [quad(vid(3, j, 0), vid(3, j + 1, 0)) for j in range(3)]
    bottom = [quad(vid(i, 0, 0), vid(i + 1, 0, 0)) for i in range(3)]
    atmosphere = [quad(vid(i + 1, 3, 0), vid(i, 3, 0)) for i in range(3)]
    box = [quad(vid(1, 1, 0), vid(1, 2, 0)),   # front face x = 0
           quad(vid(2, 2, 0), vid(2, 1, 0)),   # back face x = 0.3
           quad(vid(2, 1, 0), vid(1, 1, 0)),   # keel y = 0.9
           quad(vid(1, 2, 0), vid(2, 2, 0))]   # deck y = LEVEL + freeboard

    def patch(name, kind, faces):
        return f"    {name}\n    {{\n        type {kind};\n        faces\n        (\n" + \
               "".join(f"            {f}\n" for f in faces) + "        );\n    }\n"

    front_back = []
    for j in range(3):
        for i in range(3):
            if (i, j) == (1, 1):
                continue
            front_back.append(f"({vid(i, j, 0)} {vid(i, j + 1, 0)} {vid(i + 1, j + 1, 0)} {vid(i + 1, j, 0)})")
            front_back.append(f"({vid(i, j, 1)} {vid(i + 1, j, 1)} {vid(i + 1, j + 1, 1)} {vid(i, j + 1, 1)})")
    body = "convertToMeters 1;\n\nvertices\n(\n" + "".join(f"    ({x} {y} {z})\n" for x, y, z in verts) + ");\n\n"
    body += "blocks\n(\n" + "\n".join(blocks) + "\n);\n\nedges ();\n\nboundary\n(\n"
    body += patch("inlet", "patch", inlet) + patch("outlet", "patch", outlet)
    body += patch("bottom", "wall", bottom) + patch("atmosphere", "patch", atmosphere)
    body += patch("box", "wall", box) + patch("frontAndBack", "empty", front_back)
    body += ");\n"
    return body


def write_turbulence_fields(case, speed):
    """k, omega and nut for the k-omega SST model: 1% turbulence intensity at the inlet, a
    length scale of the draft, wall functions on the box and the bed."""
    k = max(1.5 * (0.01 * speed) ** 2, 1e-8)
    omega = k ** 0.5 / (0.09 ** 0.25 * DRAFT)
    for name, dims, value, wall in [
        ("k", "[0 2 -2 0 0 0 0]", k, "kqRWallFunction"),
        ("omega", "[0 0 -1 0 0 0 0]", omega, "omegaWallFunction"),
    ]:
        write(case, f"0/{name}", "volScalarField", name, f"""
dimensions {dims};
internalField uniform {value};
boundaryField
{{
    inlet {{ type fixedValue; value uniform {value}; }}
    outlet {{ type inletOutlet; inletValue uniform {value}; value uniform {value}; }}
    atmosphere {{ type inletOutlet; inletValue uniform {value}; value uniform {value}; }}
    bottom {{ type {wall}; value uniform {value}; }}
    box {{ type {wall}; value uniform {value}; }}
    frontAndBack {{ type empty; }}
}}
""")
    write(case, "0/nut", "volScalarField", "nut", """
dimensions [0 2 -1 0 0 0 0];
internalField uniform 0;
boundaryField
{
    inlet { type calculated; value uniform 0; }
    outlet { type calculated; value uniform 0; }
    atmosphere { type calculated; value uniform 0; }
    bottom { type nutkWallFunction; value uniform 0; }
    box { type nutkWallFunction; value uniform 0; }
    frontAndBack { type empty; }
}
""")


def control_dict(end_time, write_interval, application="interFoam"):
    """controlDict's settings for interFoam (or another VOF solver, `application`) with an
    adjustable step (Courant 0.5), up to the function objects, which each case adds after it."""
    return f"""
application {application};
startFrom startTime;
startTime 0;
stopAt endTime;
endTime {end_time};
deltaT 0.001;
writeControl adjustableRunTime;
writeInterval {write_interval};
purgeWrite 0;
writeFormat binary;
writePrecision 8;
writeCompression off;
timeFormat general;
timePrecision 6;
runTimeModifiable yes;
adjustTimeStep yes;
maxCo 0.5;
maxAlphaCo 0.5;
maxDeltaT 0.01;
"""


def write_set_fields(case, level):
    """setFieldsDict: water (alpha.water 1) in every cell and boundary face below `level` (m)."""
    write(case, "system/setFieldsDict", "dictionary", "setFieldsDict", f"""
defaultFieldValues (volScalarFieldValue alpha.water 0);
regions
(
    boxToCell {{ box (-99 -99 -99) (99 {level} 99); fieldValues (volScalarFieldValue alpha.water 1); }}
    boxToFace {{ box (-99 -99 -99) (99 {level} 99); fieldValues (volScalarFieldValue alpha.water 1); }}
);
""")


# fvSolution's entry for interFoam's volume fraction (MULES, two corrections).
INTERFOAM_ALPHA_SOLVER = """    "alpha.water.*"
    {
        nAlphaCorr 2; nAlphaSubCycles 1; cAlpha 1; MULESCorr yes; nLimiterIter 5;
        solver smoothSolver; smoother symGaussSeidel; tolerance 1e-8; relTol 0;
    }
"""


def write_numerics(case, alpha_solver=INTERFOAM_ALPHA_SOLVER):
    """The parts of an interFoam case that every reference here shares: the decomposition for
    two cores, the schemes and solvers (the volume fraction's entry `alpha_solver`, for another
    VOF solver), gravity, and water and air."""
    # For a run on two cores: decomposePar, then mpirun -np 2 interFoam -parallel.
    write(case, "system/decomposeParDict", "dictionary", "decomposeParDict",
          "numberOfSubdomains 2;\nmethod simple;\ncoeffs { n (2 1 1); }\n")
    write(case, "system/fvSchemes", "dictionary", "fvSchemes", """
ddtSchemes { default Euler; }
gradSchemes { default Gauss linear; }
divSchemes
{
    div(rhoPhi,U) Gauss linearUpwind grad(U);
    div(phi,alpha) Gauss vanLeer;
    div(phirb,alpha) Gauss linear;
    div(((rho*nuEff)*dev2(T(grad(U))))) Gauss linear;
    div(phi,k) Gauss linearUpwind grad(k);
    div(phi,omega) Gauss linearUpwind grad(omega);
}
wallDist { method meshWave; }
laplacianSchemes { default Gauss linear corrected; }
interpolationSchemes { default linear; }
snGradSchemes { default corrected; }
""")
    write(case, "system/fvSolution", "dictionary", "fvSolution", """
solvers
{
""" + alpha_solver + """    "pcorr.*" { solver PCG; preconditioner DIC; tolerance 1e-5; relTol 0; }
    p_rgh { solver GAMG; smoother DIC; tolerance 1e-7; relTol 0.01; }
    p_rghFinal { $p_rgh; relTol 0; }
    "(U|k|omega).*" { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-7; relTol 0; }
}
PIMPLE
{
    momentumPredictor no;
    nOuterCorrectors 1;
    nCorrectors 3;
    nNonOrthogonalCorrectors 0;
}
relaxationFactors { equations { ".*" 1; } }
""")
    write(case, "constant/g", "uniformDimensionedVectorField", "g",
          "dimensions [0 1 -2 0 0 0 0];\nvalue (0 -9.81 0);\n")
    write(case, "constant/transportProperties", "dictionary", "transportProperties", """
phases (water air);
water { transportModel Newtonian; nu 1e-06; rho 1000; }
air { transportModel Newtonian; nu 1.48e-05; rho 1; }
sigma 0.07;
""")


def write_fields(case, speed, body, folder="0"):
    """The initial and boundary fields U, alpha.water and p_rgh in `folder`: the water coming
    in at `speed` (m/s) over a bed moving with it, out through an outlet that keeps its mean
    speed (closed at both ends at rest), air above, and the no-slip body patch `body`."""
    u = f"({speed} 0 0)"
    # At rest the tank is closed at both ends (a mean outflow velocity of zero is not defined).
    if speed == 0:
        outlet_u = "type fixedValue; value uniform (0 0 0);"
        outlet_p = "type fixedFluxPressure; value uniform 0;"
    else:
        outlet_u = f"type outletPhaseMeanVelocity; alpha alpha.water; Umean {speed}; value uniform {u};"
        outlet_p = "type zeroGradient;"
    write(case, f"{folder}/U", "volVectorField", "U", f"""
dimensions [0 1 -1 0 0 0 0];
internalField uniform {u};
boundaryField
{{
    inlet {{ type fixedValue; value uniform {u}; }}
    outlet {{ {outlet_u} }}
    bottom {{ type fixedValue; value uniform {u}; }}
    atmosphere {{ type pressureInletOutletVelocity; value uniform (0 0 0); }}
    {body} {{ type noSlip; }}
    frontAndBack {{ type empty; }}
}}
""")
    write(case, f"{folder}/alpha.water", "volScalarField", "alpha.water", f"""
dimensions [0 0 0 0 0 0 0];
internalField uniform 0;
boundaryField
{{
    inlet {{ type fixedValue; value uniform 0; }}
    outlet {{ type variableHeightFlowRate; lowerBound 0; upperBound 1; value uniform 0; }}
    bottom {{ type zeroGradient; }}
    atmosphere {{ type inletOutlet; inletValue uniform 0; value uniform 0; }}
    {body} {{ type zeroGradient; }}
    frontAndBack {{ type empty; }}
}}
""")
    write(case, f"{folder}/p_rgh", "volScalarField", "p_rgh", f"""
dimensions [1 -1 -2 0 0 0 0];
internalField uniform 0;
boundaryField
{{
    inlet {{ type fixedFluxPressure; value uniform 0; }}
    outlet {{ {outlet_p} }}
    bottom {{ type fixedFluxPressure; value uniform 0; }}
    atmosphere {{ type totalPressure; p0 uniform 0; }}
    {body} {{ type fixedFluxPressure; value uniform 0; }}
    frontAndBack {{ type empty; }}
}}
""")


def write_case(case, speed, end_time, scale, freeboard, turbulence=False):
    os.makedirs(case, exist_ok=True)
    write(case, "system/blockMeshDict", "dictionary", "blockMeshDict", block_mesh(scale, freeboard))
    write(case, "system/controlDict", "dictionary", "controlDict", control_dict(end_time, 5) + """functions
{
    forces
    {
        type forces;
        libs ("libforces.so");
        writeControl timeStep;
        writeInterval 5;
        patches (box);
        rho rho;
        CofR (0.15 1.0 0.5);
    }
    ahead
    {
        type sets;
        libs ("libsampling.so");
        writeControl adjustableRunTime;
        writeInterval 0.25;
        interpolationScheme cellPoint;
        setFormat raw;
        fields (U alpha.water);
        sets
        (
            d2 { type uniform; axis y; start (-0.2 0.85 0.5); end (-0.2 1.05 0.5); nPoints 81; }
            d25 { type uniform; axis y; start (-0.25 0.85 0.5); end (-0.25 1.05 0.5); nPoints 81; }
            d3 { type uniform; axis y; start (-0.3 0.85 0.5); end (-0.3 1.05 0.5); nPoints 81; }
        );
    }
}
""")
    write_numerics(case)
    write_set_fields(case, LEVEL)
    if turbulence:
        write(case, "constant/turbulenceProperties", "dictionary", "turbulenceProperties",
              "simulationType RAS;\nRAS { RASModel kOmegaSST; turbulence on; printCoeffs on; }\n")
        write_turbulence_fields(case, speed)
    else:
        write(case, "constant/turbulenceProperties", "dictionary", "turbulenceProperties",
              "simulationType laminar;\n")
    write_fields(case, speed, "box")
    print(f"wrote {case}: tow speed {speed} m/s, {end_time} s, mesh scale {scale}, freeboard {freeboard} m, "
          f"{'k-omega SST' if turbulence else 'laminar'}")


def read_forces(case, column=2):
    """(time, force N per metre) rows of the forces function object: the total's vertical
    component (column 2), or its x component with column 1."""
    rows = []
    base = os.path.join(case, "postProcessing", "forces")
    if not os.path.isdir(base):
        sys.exit(f"{case}: no postProcessing/forces (run interFoam in the case first)")
    for start in sorted(os.listdir(base), key=float):
        path = os.path.join(base, start, "force.dat")
        for line in open(path):
            if line.startswith("#") or not line.strip():
                continue
            parts = line.replace("(", " ").replace(")", " ").split()
            rows.append((float(parts[0]), float(parts[column])))  # t, total Fx, Fy, Fz
    return rows


def mean_force(case, average, column=2):
    """The vertical force's (or with column 1 the x force's) time mean over the run's last
    `average` seconds (N/m; the samples' time steps vary, so each interval is weighted by its
    length), and the end time."""
    rows = read_forces(case, column)
    t_end = rows[-1][0]
    sel = [(t, f) for t, f in rows if t >= t_end - average]
    if len(sel) < 2:
        sys.exit(f"{case}: fewer than two force samples in the last {average} s")
    area = sum(0.5 * (f0 + f1) * (t1 - t0) for (t0, f0), (t1, f1) in zip(sel, sel[1:]))
    return area / (sel[-1][0] - sel[0][0]), t_end


def deficit(case, speed, average):
    """The flux lost over the draft, 2-3 drafts ahead, averaged over the lines and the last
    `average` seconds of samples (m)."""
    base = os.path.join(case, "postProcessing", "ahead")
    times = sorted((d for d in os.listdir(base)), key=float)
    t_end = float(times[-1])
    values = []
    profile = {}
    for t in times:
        if float(t) < t_end - average:
            continue
        for name in ("d2", "d25", "d3"):
            path = os.path.join(base, t, f"{name}_U.xy")
            if not os.path.exists(path):
                continue
            pts = [list(map(float, line.split())) for line in open(path) if line.strip()]
            # y, Ux, Uy, Uz on 81 points 0.85-1.05; integrate 1 - u/U over the keel's depth to the still level
            inside = [(y, ux) for y, ux, *_ in pts if LEVEL - DRAFT <= y <= LEVEL]
            for y, ux in inside:
                profile.setdefault(round(LEVEL - y, 4), []).append(ux / speed)
            total = 0.0
            for (y0, u0), (y1, u1) in zip(inside, inside[1:]):
                total += (y1 - y0) * (1 - 0.5 * (u0 + u1) / speed)
            values.append(total)
    profile = {depth: sum(v) / len(v) for depth, v in sorted(profile.items())}
    return sum(values) / len(values), profile, t_end


def measure(case, still, average):
    f_tow, t_tow = mean_force(case, average)
    print(f"{case}: vertical force on the box {f_tow:.2f} N/m, mean over {t_tow - average:.1f}-{t_tow:.1f} s")
    speed = None
    for line in open(os.path.join(case, "0", "U")):
        if line.strip().startswith("internalField"):
            speed = float(line.split("(")[1].split()[0])
    if still:
        # The box at rest is steady once the first second's settling is over: its last 5 s.
        f_still, _ = mean_force(still, STILL_AVERAGE)
        squat = (f_still - f_tow) / (RHO * G * B)
        print(f"{still}: {f_still:.2f} N/m at rest (Archimedes: {RHO * G * B * DRAFT:.2f}); "
              f"squat {squat * 1000:+.2f} mm ({squat / DRAFT * 100:+.2f}% of the draft; + is down)")
    if speed:
        d, profile, t = deficit(case, speed, average)
        print(f"flux lost over the draft two to three drafts ahead: {d * 100:.2f} cm (inviscid flow past a plate: 0.65)")
        print("u/U two to three drafts ahead by depth below the still level (m): " +
              ", ".join(f"{depth:.3f}: {u:.2f}" for depth, u in profile.items() if round(depth * 1000) % 10 == 0))


if __name__ == "__main__":
    cli = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    cli.add_argument("--write", metavar="CASE")
    cli.add_argument("--speed", type=float, default=0.3)
    cli.add_argument("--end", type=float, default=20.0)
    cli.add_argument("--scale", type=float, default=1.0, help="cell counts times this (mesh study)")
    cli.add_argument("--freeboard", type=float, default=0.1,
                     help="the box's height above the still level (m; 0.1 is the case's box)")
    cli.add_argument("--turbulence", action="store_true", help="k-omega SST instead of laminar")
    cli.add_argument("--measure", metavar="CASE")
    cli.add_argument("--still", metavar="CASE")
    cli.add_argument("--average", type=float, default=5.0)
    a = cli.parse_args()
    if a.write:
        write_case(a.write, a.speed, a.end, a.scale, a.freeboard, a.turbulence)
    elif a.measure:
        measure(a.measure, a.still, a.average)
    else:
        cli.print_help()
        sys.exit(2)
