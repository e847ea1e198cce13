#!/usr/bin/python3
"""Writes the pimpleFoam case of bench/openfoam_cfd.sh: the set-up of `ember bench cfd`.

  write_case.py CASE --dt DT --steps N --speed U   system/, constant/ and 0/ dictionaries
  write_case.py CASE --patch-types                 after gmshToFoam: front/back empty, walls
  write_case.py CASE --decompose N                 system/decomposeParDict for N ranks

Gas: air (rho 1.225 kg/m3, mu 1.72e-5 Pa s, so nu = mu / rho), k-epsilon with standard wall
functions (kqRWallFunction, epsilonWallFunction, nutkWallFunction), inlet 5 % intensity and a
length scale of 15 mm (the values ember's bench uses). Temperature: OpenFOAM's scalarTransport
function object with D = nu / Pr + nu_t / Pr_t, Pr = mu c_p / k = 0.715, Pr_t = 0.85, inlet 273 K,
tube 373 K (fixed value, no thermal wall function), side walls adiabatic. Numerics: Euler in
time, linearUpwind for U and T, upwind for k and epsilon (as ember), least-squares gradients (as
ember), corrected Laplacians, PIMPLE with 1 outer corrector, 2 pressure correctors and no
non-orthogonal correctors, GAMG for the pressure, symmetric Gauss-Seidel for the rest, no
under-relaxation. Tolerances: docs/bench-cfd.md.
"""
import argparse
import math
import pathlib
import re

HEADER = """FoamFile
{{
    version 2.0;
    format ascii;
    class {cls};
    location "{loc}";
    object {obj};
}}
"""

RHO, MU, CP, K_F = 1.225, 1.72e-5, 1006.0, 0.0242
PR_T = 0.85
INTENSITY, LENGTH_SCALE, C_MU = 0.05, 0.015, 0.09
T_INLET, T_TUBE = 273.0, 373.0

# Solver tolerances (OpenFOAM's normalised residual: docs/bench-cfd.md).
P_TOL, P_REL = 1e-6, 0.01
OTHER_TOL = 1e-6


def write(case, loc, obj, body, cls="dictionary"):
    path = case / loc / obj
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(HEADER.format(cls=cls, loc=loc, obj=obj) + body)


def field(case, name, cls, dims, internal, patches):
    body = f"dimensions {dims};\ninternalField uniform {internal};\nboundaryField\n{{\n"
    for patch, entries in patches.items():
        body += f"    {patch}\n    {{\n" + "".join(f"        {e};\n" for e in entries) + "    }\n"
    body += '    "(front|back)"\n    {\n        type empty;\n    }\n}\n'
    write(case, "0", name, body, cls)


def write_case(case, dt, steps, speed):
    nu = MU / RHO
    k_in = 1.5 * (speed * INTENSITY) ** 2
    eps_in = C_MU**0.75 * k_in**1.5 / LENGTH_SCALE
    prandtl = MU * CP / K_F
    write(case, "system", "controlDict", f"""application pimpleFoam;
startFrom startTime;
startTime 0;
stopAt endTime;
endTime {steps * dt:.10g};
deltaT {dt:g};
writeControl timeStep;
writeInterval 100000000;  // no field output inside the timed steps
purgeWrite 0;
writeFormat ascii;
writePrecision 8;
timeFormat general;
timePrecision 8;
runTimeModifiable false;  // no re-reading of the dictionaries every step
adjustTimeStep no;
functions
{{
    T
    {{
        type scalarTransport;
        libs ("libsolverFunctionObjects.so");
        field T;
        schemesField T;
        // D = alphaD nu + alphaDt nu_t: the gas's thermal diffusivity k / (rho c_p) = nu / Pr and
        // the turbulent one nu_t / Pr_t.
        alphaD {1.0 / prandtl:.10g};
        alphaDt {1.0 / PR_T:.10g};
    }}
}}
""")
    write(case, "system", "fvSchemes", """ddtSchemes { default Euler; }
gradSchemes { default leastSquares; }
divSchemes
{
    default none;
    div(phi,U) Gauss linearUpwind grad(U);
    div(phi,T) Gauss linearUpwind grad(T);
    div(phi,k) Gauss upwind;
    div(phi,epsilon) Gauss upwind;
    div((nuEff*dev2(T(grad(U))))) Gauss linear;
}
laplacianSchemes { default Gauss linear corrected; }
interpolationSchemes { default linear; }
snGradSchemes { default corrected; }
""")
    write(case, "system", "fvSolution", f"""solvers
{{
    p
    {{
        solver GAMG;
        smoother GaussSeidel;
        tolerance {P_TOL:g};
        relTol {P_REL:g};
    }}
    pFinal
    {{
        $p;
        relTol 0;
    }}
    "(U|k|epsilon|T)"
    {{
        solver smoothSolver;
        smoother symGaussSeidel;
        tolerance {OTHER_TOL:g};
        relTol 0;
    }}
    "(U|k|epsilon|T)Final"
    {{
        $U;
    }}
}}
PIMPLE
{{
    nOuterCorrectors 1;
    nCorrectors 2;
    nNonOrthogonalCorrectors 0;
    momentumPredictor yes;
}}
relaxationFactors
{{
    equations {{ ".*" 1; }}
}}
""")
    write(case, "constant", "transportProperties",
          f"transportModel Newtonian;\nnu {nu:.10g};\n")
    write(case, "constant", "turbulenceProperties", """simulationType RAS;
RAS
{
    RASModel kEpsilon;
    turbulence on;
    printCoeffs on;
}
""")
    wall = "(walls|tube)"
    field(case, "U", "volVectorField", "[0 1 -1 0 0 0 0]", f"(0 {speed:g} 0)", {
        "inlet": ["type fixedValue", f"value uniform (0 {speed:g} 0)"],
        "outlet": ["type zeroGradient"],
        f'"{wall}"': ["type noSlip"],
    })
    field(case, "p", "volScalarField", "[0 2 -2 0 0 0 0]", "0", {
        "inlet": ["type zeroGradient"],
        "outlet": ["type fixedValue", "value uniform 0"],
        f'"{wall}"': ["type zeroGradient"],
    })
    field(case, "k", "volScalarField", "[0 2 -2 0 0 0 0]", f"{k_in:.10g}", {
        "inlet": ["type fixedValue", f"value uniform {k_in:.10g}"],
        "outlet": ["type zeroGradient"],
        f'"{wall}"': ["type kqRWallFunction", f"value uniform {k_in:.10g}"],
    })
    field(case, "epsilon", "volScalarField", "[0 2 -3 0 0 0 0]", f"{eps_in:.10g}", {
        "inlet": ["type fixedValue", f"value uniform {eps_in:.10g}"],
        "outlet": ["type zeroGradient"],
        f'"{wall}"': ["type epsilonWallFunction", f"value uniform {eps_in:.10g}"],
    })
    field(case, "nut", "volScalarField", "[0 2 -1 0 0 0 0]", "0", {
        "inlet": ["type calculated", "value uniform 0"],
        "outlet": ["type calculated", "value uniform 0"],
        f'"{wall}"': ["type nutkWallFunction", "value uniform 0"],
    })
    field(case, "T", "volScalarField", "[0 0 0 1 0 0 0]", f"{T_INLET:g}", {
        "inlet": ["type fixedValue", f"value uniform {T_INLET:g}"],
        "outlet": ["type zeroGradient"],
        "walls": ["type zeroGradient"],
        "tube": ["type fixedValue", f"value uniform {T_TUBE:g}"],
    })


def patch_types(case):
    """gmshToFoam makes every patch a `patch`: front and back become empty, walls and tube walls."""
    path = case / "constant" / "polyMesh" / "boundary"
    text = path.read_text()
    kinds = {"front": "empty", "back": "empty", "walls": "wall", "tube": "wall"}
    for name, kind in kinds.items():
        pattern = re.compile(r"(\n\s*" + name + r"\s*\{[^}]*?type\s+)\w+;(\s*physicalType\s+\w+;)?")
        text, n = pattern.subn(r"\g<1>" + kind + ";", text)
        if n != 1:
            raise SystemExit(f"write_case.py: patch {name} not found in {path}")
    path.write_text(text)


def decompose(case, n):
    # Debian's OpenFOAM ships scotch, metis and kahip as dummy stubs: cut the bed into n vertical
    # strips instead. The mesh is mirror-symmetric about the tube's axis, so two strips hold the
    # same number of cells, with one interface of about 230 faces up the middle.
    write(case, "system", "decomposeParDict",
          f"numberOfSubdomains {n};\nmethod simple;\nsimpleCoeffs\n{{\n    n ({n} 1 1);\n"
          "    delta 0.001;\n}\n")


def main():
    a = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    a.add_argument("case", type=pathlib.Path)
    a.add_argument("--dt", type=float)
    a.add_argument("--steps", type=int)
    a.add_argument("--speed", type=float, default=1.2)
    a.add_argument("--patch-types", action="store_true")
    a.add_argument("--decompose", type=int)
    o = a.parse_args()
    if o.patch_types:
        patch_types(o.case)
    elif o.decompose:
        decompose(o.case, o.decompose)
    else:
        if o.dt is None or o.steps is None or not math.isfinite(o.dt):
            raise SystemExit("write_case.py: --dt and --steps are needed")
        write_case(o.case, o.dt, o.steps, o.speed)


if __name__ == "__main__":
    main()
