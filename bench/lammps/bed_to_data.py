#!/usr/bin/python3
"""Convert ember's cached DEM bed (HDF5 restart file) into a LAMMPS data file.

Usage: /usr/bin/python3 bench/lammps/bed_to_data.py BED.h5 OUT.data OUT_params.lmp

Writes
  OUT.data        atom_style sphere data file: "id type diameter density x y z" with z = 0, plus a
                  Velocities section "id vx vy vz wx wy wz" (omega about z only).
  OUT_params.lmp  LAMMPS variables for the contact law, computed from the bed's particle mass so
                  that LAMMPS's gran/hooke/history reproduces ember's linear spring-dashpot for a
                  particle-particle contact (see docs/bench-dem.md):
                    kn, kt = 2/7 kn, gamma_n = eta_n / m*, gamma_t = eta_t / m*, xmu,
                    plus the bed's particle count and total mass for a check in the input.

Mass: the data file's density is chosen so that LAMMPS's mass formula gives ember's mass exactly.
LAMMPS 2022 (Debian bookworm) uses the sphere volume pi d^3 / 6 in read_data also in 2D; newer
LAMMPS versions may use the disc area pi d^2 / 4 in 2D. The formula is picked by --mass-formula
(default sphere); the LAMMPS input checks the total mass against ember's and stops on a mismatch.
Needs numpy and h5py: call it with /usr/bin/python3 (Debian's python3-h5py, python3-numpy).
"""

import argparse
import math
import sys

import h5py
import numpy as np

# ember's contact parameters for cases/paper/case1_fill.yaml (rolling friction is left out: LAMMPS's
# gran/hooke/history has none, so only ember's rolling=off rows are compared).
KN = 1.0e4          # N/m
KT_RATIO = 2.0 / 7.0
RESTITUTION = 0.9
XMU = 0.3


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("bed")
    ap.add_argument("data")
    ap.add_argument("params")
    ap.add_argument("--mass-formula", choices=["sphere", "disc"], default="sphere",
                    help="LAMMPS's read_data mass formula in 2D (sphere: Debian's 2022 LAMMPS)")
    ap.add_argument("--box", type=float, nargs=4, default=[-0.001, 0.151, -0.005, 0.755],
                    metavar=("XLO", "XHI", "YLO", "YHI"))
    a = ap.parse_args()

    with h5py.File(a.bed, "r") as f:
        p = f["particles"]
        ids = np.asarray(p["id"][...], dtype=np.int64)
        x, y = np.asarray(p["x"][...]), np.asarray(p["y"][...])
        vx, vy = np.asarray(p["vx"][...]), np.asarray(p["vy"][...])
        omega = np.asarray(p["omega"][...])
        radius, mass = np.asarray(p["radius"][...]), np.asarray(p["mass"][...])
        inertia = np.asarray(p["inertia"][...])
    n = len(x)
    d = 2.0 * radius

    # LAMMPS's fix nve/sphere uses I = 2/5 m r^2 (solid sphere); ember's bed must agree.
    rel = np.max(np.abs(inertia / (0.4 * mass * radius**2) - 1.0))
    if rel > 1e-9:
        sys.exit(f"bed_to_data: ember's inertia differs from 2/5 m r^2 by {rel:g} (relative)")

    xlo, xhi, ylo, yhi = a.box
    if x.min() - radius.max() < xlo or x.max() + radius.max() > xhi or \
       y.min() - radius.max() < ylo or y.max() + radius.max() > yhi:
        sys.exit("bed_to_data: a particle lies outside the LAMMPS box")

    if a.mass_formula == "sphere":
        density = mass / (math.pi / 6.0 * d**3)
    else:
        density = mass / (math.pi / 4.0 * d**2)

    # LAMMPS ids start at 1; keep ember's order, renumbered.
    with open(a.data, "w") as out:
        out.write(f"ember bed {a.bed}: {n} particles (ember ids {ids.min()}..{ids.max()}), "
                  f"density set so that the LAMMPS mass ({a.mass_formula} formula) is ember's\n\n")
        out.write(f"{n} atoms\n1 atom types\n\n")
        out.write(f"{xlo:.17g} {xhi:.17g} xlo xhi\n{ylo:.17g} {yhi:.17g} ylo yhi\n"
                  f"-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n")
        for k in range(n):
            out.write(f"{k + 1} 1 {d[k]:.17g} {density[k]:.17g} {x[k]:.17g} {y[k]:.17g} 0\n")
        out.write("\nVelocities\n\n")
        for k in range(n):
            out.write(f"{k + 1} {vx[k]:.17g} {vy[k]:.17g} 0 0 0 {omega[k]:.17g}\n")

    # Contact law: ember's eta_n = 2 zeta sqrt(m* kn), eta_t = 2 zeta sqrt(2/7 m* kt), with
    # m* = m/2 for two equal particles; LAMMPS's damping force is meff * gamma * v, so
    # gamma = eta / m* for the particle-particle contact.
    m = float(np.median(mass))
    if np.max(np.abs(mass / m - 1.0)) > 1e-12:
        print("bed_to_data: warning: masses differ; gamma uses the median mass", file=sys.stderr)
    le = math.log(RESTITUTION)
    zeta = -le / math.sqrt(math.pi**2 + le**2)
    mstar = m / 2.0
    kt = KT_RATIO * KN
    eta_n = 2.0 * zeta * math.sqrt(mstar * KN)
    eta_t = 2.0 * zeta * math.sqrt((2.0 / 7.0) * mstar * kt)
    gamma_n, gamma_t = eta_n / mstar, eta_t / mstar
    with open(a.params, "w") as out:
        out.write(f"# from {a.bed}: m = {m:.17g} kg, m* = m/2, zeta = {zeta:.17g}\n")
        out.write(f"# eta_n = {eta_n:.17g} N s/m, eta_t = {eta_t:.17g} N s/m\n")
        out.write(f"variable kn equal {KN:.17g}\n")
        out.write(f"variable kt equal {kt:.17g}\n")
        out.write(f"variable gamma_n equal {gamma_n:.17g}\n")
        out.write(f"variable gamma_t equal {gamma_t:.17g}\n")
        out.write(f"variable xmu equal {XMU:.17g}\n")
        out.write(f"variable ember_n equal {n}\n")
        out.write(f"variable ember_mass equal {mass.sum():.17g}\n")
    print(f"bed_to_data: {n} particles, d = {np.median(d):g} m, m = {m:.6g} kg, "
          f"gamma_n = {gamma_n:.6g} 1/s, gamma_t = {gamma_t:.6g} 1/s -> {a.data}")


if __name__ == "__main__":
    main()
