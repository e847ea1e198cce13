// Internal to ember_cfd (compiled with OpenMP): sums over the faces of each cell, so that the
// face loops of the assembly, which would scatter into the owner and the neighbour of each face
// (a write race on threads), become gathers that each thread does for its own cells. The sum
// runs over a cell's faces in the mesh's cell-to-face order, whatever the thread count: results
// do not depend on the number of threads.
#pragma once

#include <span>

#include "mesh/mesh.hpp"

namespace ember::cfd::detail {

// out[c] += sum over the faces f of c of (c == owner[f] ? owner_part(f) : neighbour_part(f));
// boundary faces have only an owner. T is double or Vec3.
template <class T, class OwnerPart, class NeighbourPart>
void gather_faces(const mesh::Mesh& m, std::span<T> out, OwnerPart owner_part,
                  NeighbourPart neighbour_part) {
  const int nc = m.n_cells();
  const int* offsets = m.cell_face_offsets.data();
  const int* faces = m.cell_faces.data();
  const int* owner = m.owner.data();
#pragma omp parallel for schedule(static)
  for (int c = 0; c < nc; ++c) {
    T sum{};
    for (int k = offsets[c]; k < offsets[c + 1]; ++k) {
      const int f = faces[k];
      if (owner[f] == c) {
        sum += owner_part(f);
      } else {
        sum += neighbour_part(f);
      }
    }
    out[c] += sum;
  }
}

}  // namespace ember::cfd::detail
