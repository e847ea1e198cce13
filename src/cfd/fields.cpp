#include "cfd/fields.hpp"

#include "core/parallel.hpp"

namespace ember::cfd {

void interpolate(const mesh::Mesh& m, std::span<const double> cell, std::span<double> face) {
  const int ni = m.n_internal_faces();
  const int nf = m.n_faces();
  parallel_for(nf, [&](int f) {
    if (f < ni) {
      const double w = m.face_weights[f];
      face[f] = w * cell[m.owner[f]] + (1.0 - w) * cell[m.neighbour[f]];
    } else {
      face[f] = cell[m.owner[f]];
    }
  });
}

}  // namespace ember::cfd
