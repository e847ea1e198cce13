// Internal to ember_cfd (compiled with OpenMP): sums over the faces of each cell, so that the
// face loops of the assembly, which would scatter into the owner and the neighbour of each face
// (a write race on threads), become gathers that each thread does for its own cells. The sum
// runs over a cell's faces in the mesh's cell-to-face order, whatever the thread count: results
// do not depend on the number of threads. The loops select by indexing, not by branches:
// whether a cell owns a face is a coin toss the branch predictor cannot learn (with branches
// these loops ran at a third of the speed).
#pragma once

#include <span>

#include "core/parallel.hpp"
#include "mesh/mesh.hpp"

namespace ember::cfd::detail {

// out[c] += sum over the faces f of c of (+q[f] where c owns f, -q[f] where it is the
// neighbour): the net outflow of a face flux q (boundary faces have only an owner).
inline void gather_antisymmetric(const mesh::Mesh& m, std::span<const double> q,
                                 std::span<double> out) {
  const int nc = m.n_cells();
  const int* offsets = m.cell_face_offsets.data();
  const int* faces = m.cell_faces.data();
  const int* owner = m.owner.data();
  const double* qf = q.data();
  double* o = out.data();
  parallel_for(nc, [&](int c) {
    double sum = 0.0;
    for (int k = offsets[c]; k < offsets[c + 1]; ++k) {
      const int f = faces[k];
      const double sign[2] = {qf[f], -qf[f]};
      sum += sign[owner[f] != c];
    }
    o[c] += sum;
  });
}

// out[c] += sum over the faces f of c of owner_part[f] where c owns f and neighbour_part[f]
// where it is the neighbour. Both arrays are read at every face index of the cell, so both must
// hold n_faces() values (the neighbour part of a boundary face is never used).
inline void gather_internal_sides(const mesh::Mesh& m, std::span<const double> owner_part,
                                  std::span<const double> neighbour_part, std::span<double> out) {
  const int nc = m.n_cells();
  const int ni = m.n_internal_faces();
  const int* offsets = m.cell_face_offsets.data();
  const int* faces = m.cell_faces.data();
  const int* owner = m.owner.data();
  const double* op = owner_part.data();
  const double* np = neighbour_part.data();
  double* o = out.data();
  parallel_for(nc, [&](int c) {
    double sum = 0.0;
    for (int k = offsets[c]; k < offsets[c + 1]; ++k) {
      const int f = faces[k];
      if (f >= ni) continue;
      const double part[2] = {op[f], np[f]};
      sum += part[owner[f] != c];
    }
    o[c] += sum;
  });
}

}  // namespace ember::cfd::detail
