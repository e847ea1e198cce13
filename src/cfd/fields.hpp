// Cell and face fields on the face-addressed mesh. A field is a plain array indexed like the
// mesh: cell fields by cell, face fields by face (internal faces first, then the patches), so
// the assembly loops read them without indirection and the MPI halo can later append cells.
#pragma once

#include <span>
#include <vector>

#include "core/vec.hpp"
#include "mesh/mesh.hpp"

namespace ember::cfd {

using CellScalarField = std::vector<double>;  // n_cells
using CellVectorField = std::vector<Vec3>;    // n_cells
using FaceScalarField = std::vector<double>;  // n_faces; a flux is positive out of the owner

// Linear interpolation to the faces, phi_f = w phi_P + (1 - w) phi_N (Ferziger & Peric Eq.
// 4.18); boundary faces take the owner value (callers that know a boundary value overwrite it).
// The same into an existing array of n_faces() (no allocation: for the time loop); the faces
// on the OpenMP threads (fields.cpp), each on its own, so the result is the same on any number.
void interpolate(const mesh::Mesh& m, std::span<const double> cell, std::span<double> face);
[[nodiscard]] inline FaceScalarField interpolate(const mesh::Mesh& m,
                                                 std::span<const double> cell) {
  FaceScalarField face(m.n_faces());
  interpolate(m, cell, face);
  return face;
}

// One Cartesian component of a vector field.
[[nodiscard]] inline CellScalarField component(std::span<const Vec3> v, int k) {
  CellScalarField c(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) c[i] = v[i][k];
  return c;
}

}  // namespace ember::cfd
