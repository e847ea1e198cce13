#!/usr/bin/env bash
# install-peers.sh: install the peer codes that bench/lammps_dem.sh and bench/openfoam_cfd.sh
# compare ember against.
# Not part of ember's own install. Debian/Ubuntu only (apt-get); idempotent: packages already
# present are left alone and nothing is fetched.
#
#   lammps        LAMMPS (binary `lmp`, with the GRANULAR and OPENMP packages in Debian's build)
#   openmpi-bin   mpirun, in case a LAMMPS build lacks OPENMP (lammps_dem.sh then uses MPI)
#   python3-h5py  reads ember's HDF5 restart file (the cached bed) for /usr/bin/python3
#   python3-numpy
#   openfoam      OpenFOAM v1912 (pimpleFoam, gmshToFoam, decomposePar; bench/openfoam_cfd.sh)
#   gmsh          meshes the .geo for OpenFOAM (ember links libgmsh; the binary is separate)
set -euo pipefail

packages=(lammps openmpi-bin python3-h5py python3-numpy openfoam gmsh)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-peers: all present (${packages[*]})"
else
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  echo "install-peers: installing ${missing[*]}"
  $SUDO apt-get update
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
fi

command -v lmp >/dev/null || { echo "install-peers: lmp not on PATH after install" >&2; exit 1; }
/usr/bin/python3 -c "import h5py, numpy" || { echo "install-peers: h5py/numpy missing for /usr/bin/python3" >&2; exit 1; }
command -v pimpleFoam >/dev/null || { echo "install-peers: pimpleFoam not on PATH after install" >&2; exit 1; }
echo "install-peers: lmp = $(command -v lmp), pimpleFoam = $(command -v pimpleFoam)"
