#include "coupling/smoothing.hpp"

#include <fmt/format.h>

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
  factors_.analyse(a);
  if (!factors_.factorize(a)) {
    throw Error("smoothing: the factorisation of the smoothing matrix failed");
  }
}

template <int Fields>
void CellSmoothing::solve(std::span<const std::span<double>> fields, Work& w) const {
  const auto n = static_cast<std::size_t>(mesh_.n_cells());
  w.panel.resize(n * Fields);
  double* y = w.panel.data();
  for (std::size_t c = 0; c < n; ++c) {
    const auto r = static_cast<std::size_t>(factors_.factor_row(static_cast<int>(c))) * Fields;
    for (int f = 0; f < Fields; ++f) y[r + f] = mesh_.cell_volumes[c] * fields[f][c];
  }
  factors_.solve_panel(w.panel, Fields);
  for (std::size_t c = 0; c < n; ++c) {
    const auto r = static_cast<std::size_t>(factors_.factor_row(static_cast<int>(c))) * Fields;
    for (int f = 0; f < Fields; ++f) fields[f][c] = y[r + f];
  }
}

void CellSmoothing::smooth(std::span<const std::span<double>> fields, Work& work) const {
  const auto n = static_cast<std::size_t>(mesh_.n_cells());
  for (const auto& field : fields) {
    if (field.size() != n) {
      throw Error(fmt::format("smoothing: a field of {} values for {} cells", field.size(), n));
    }
  }
  // A few at a time: a row of the panel then fits a cache line with room to spare.
  constexpr std::size_t kAtOnce = cfd::SparseLdlt::kMaxFields;
  for (std::size_t first = 0; first < fields.size(); first += kAtOnce) {
    const std::span<const std::span<double>> part =
        fields.subspan(first, std::min(kAtOnce, fields.size() - first));
    switch (part.size()) {
      case 1:
        solve<1>(part, work);
        break;
      case 2:
        solve<2>(part, work);
        break;
      case 3:
        solve<3>(part, work);
        break;
      default:
        solve<4>(part, work);
        break;
    }
  }
}

void CellSmoothing::smooth(std::span<double> phi, Work& work) const {
  const std::array<std::span<double>, 1> one{phi};
  smooth(one, work);
}

}  // namespace ember::coupling
