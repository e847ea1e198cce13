#include "coupling/void_fraction.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"

namespace ember::coupling {

VoidFraction::VoidFraction(const mesh::Mesh& mesh, const CellLocator& locator,
                           VoidFractionSettings settings)
    : mesh_(mesh), locator_(locator), settings_(settings) {
  if (!(settings_.depth > 0)) throw Error("void fraction: the cell depth d_p must be positive");
  if (settings_.sample_points < 1) throw Error("void fraction: at least one sample point");
  // Vogel's spiral: point k at radius sqrt((k + 1/2) / N), angle k times the golden angle; each
  // stands for an equal area of the disk.
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  const int n = settings_.sample_points;
  for (int k = 0; k < n; ++k) {
    const double rho = std::sqrt((k + 0.5) / n);
    samples_.push_back({{rho * std::cos(k * golden), rho * std::sin(k * golden)}});
  }
  solids_volume_.assign(static_cast<std::size_t>(mesh.n_cells()), 0.0);
  void_fraction_.assign(static_cast<std::size_t>(mesh.n_cells()), 1.0);
}

void VoidFraction::compute(const dem::ParticleStore2& p) {
  std::fill(solids_volume_.begin(), solids_volume_.end(), 0.0);
  outside_ = 0;
  shares_.offsets.assign(1, 0);
  shares_.cells.clear();
  shares_.weights.clear();
  const double weight = 1.0 / static_cast<double>(samples_.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2 centre = p.position(i);
    const int home = locator_.locate(centre);
    if (home < 0) {
      ++outside_;
      shares_.offsets.push_back(static_cast<std::uint32_t>(shares_.cells.size()));
      continue;
    }
    const double r = p.radius[i];
    const std::size_t first = shares_.cells.size();
    // A particle wholly inside its cell (the common case in cells larger than a particle) puts
    // every sample point there: no need to locate them.
    if (locator_.distance_to_edges(home, centre) >= r) {
      shares_.cells.push_back(home);
      shares_.weights.push_back(1.0);
    } else {
      for (const Vec2& s : samples_) {
        const Vec2 at = centre + r * s;
        int cell = locator_.contains(home, at) ? home : locator_.locate(at);
        if (cell < 0) cell = home;
        std::size_t k = first;
        while (k < shares_.cells.size() && shares_.cells[k] != cell) ++k;
        if (k == shares_.cells.size()) {
          shares_.cells.push_back(cell);
          shares_.weights.push_back(0.0);
        }
        shares_.weights[k] += weight;
      }
    }
    const double volume = 4.0 / 3.0 * std::numbers::pi * r * r * r;
    for (std::size_t k = first; k < shares_.cells.size(); ++k) {
      solids_volume_[static_cast<std::size_t>(shares_.cells[k])] += shares_.weights[k] * volume;
    }
    shares_.offsets.push_back(static_cast<std::uint32_t>(shares_.cells.size()));
  }
  for (int c = 0; c < mesh_.n_cells(); ++c) {
    void_fraction_[static_cast<std::size_t>(c)] =
        std::max(settings_.minimum, unbounded_void_fraction(c));
  }
}

double VoidFraction::unbounded_void_fraction(int cell) const {
  const auto c = static_cast<std::size_t>(cell);
  return 1.0 - solids_volume_[c] / (mesh_.cell_volumes[c] * settings_.depth);  // Eq. 20
}

}  // namespace ember::coupling
