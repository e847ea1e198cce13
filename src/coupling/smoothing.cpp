#include "coupling/smoothing.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "cfd/boundary_condition.hpp"
#include "cfd/discretisation.hpp"
#include "core/error.hpp"

namespace ember::coupling {

CellSmoothing::CellSmoothing(const mesh::Mesh& mesh, double sigma) : mesh_(mesh) {
  if (!(sigma > 0) || !std::isfinite(sigma)) {
    throw Error(fmt::format("smoothing: the kernel width must be positive, got {}", sigma));
  }
  // (V - L^2 lap) with L^2 = sigma^2 / 2 and no flux through the boundary.
  const double l2 = 0.5 * sigma * sigma;
  cfd::BoundaryCoefficients no_flux(mesh);
  for (int f = mesh.n_internal_faces(); f < mesh.n_faces(); ++f) {
    no_flux.set_fixed_gradient(f - mesh.n_internal_faces(), cfd::boundary_delta(mesh, f), 0.0);
  }
  cfd::LinearSystem system(mesh);
  const std::vector<double> gamma(static_cast<std::size_t>(mesh.n_faces()), l2);
  cfd::add_diffusion(mesh, gamma, no_flux, {}, system);
  for (int c = 0; c < mesh.n_cells(); ++c) system.diag[c] += mesh.cell_volumes[c];
  const cfd::SparsityPattern pattern(mesh);
  cfd::SparseMatrix a = pattern.make_matrix();
  pattern.fill(system, a);
  factors_.compute(a);
  if (factors_.info() != Eigen::Success) {
    throw Error("smoothing: the factorisation of the smoothing matrix failed");
  }
}

void CellSmoothing::smooth(std::span<const std::span<double>> fields, std::span<Work> work) const {
  // One field per thread: the solves only read the factors, and each field has its own work
  // vectors, so the result does not depend on the thread count.
  if (work.size() < fields.size()) {
    throw Error(
        fmt::format("smoothing: {} work vectors for {} fields", work.size(), fields.size()));
  }
  const auto n = static_cast<int>(fields.size());
#pragma omp parallel for schedule(static, 1) num_threads(std::clamp(n, 1, omp_get_max_threads()))
  for (int k = 0; k < n; ++k) {
    smooth(fields[static_cast<std::size_t>(k)], work[static_cast<std::size_t>(k)]);
  }
}

void CellSmoothing::smooth(std::span<double> phi, Work& w) const {
  const int nc = mesh_.n_cells();
  w.rhs.resize(nc);
  for (int c = 0; c < nc; ++c) w.rhs[c] = mesh_.cell_volumes[c] * phi[c];
  w.solution = factors_.solve(w.rhs);
  for (int c = 0; c < nc; ++c) phi[c] = w.solution[c];
}

}  // namespace ember::coupling
