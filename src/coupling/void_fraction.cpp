#include "coupling/void_fraction.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "core/error.hpp"

namespace ember::coupling {

VoidFraction::VoidFraction(const mesh::Mesh& mesh, const CellLocator& locator,
                           VoidFractionSettings settings)
    : mesh_(mesh), locator_(locator), settings_(settings) {
  if (!(settings_.depth > 0)) throw Error("void fraction: the cell depth d_p must be positive");
  if (settings_.sample_points < 1) throw Error("void fraction: at least one sample point");
  if (settings_.smoothing_width > 0) {
    smoothing_ = std::make_unique<CellSmoothing>(mesh, settings_.smoothing_width);
  }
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

void VoidFraction::shares_of(const dem::ParticleStore2& p, std::size_t i, Chunk& out) {
  const Vec2 centre = p.position(i);
  const double r = p.radius[i];
  // Its cell, and the faces of it a sample point can be outside of: those within r of the centre.
  const CellLocator::Disk disk = locator_.locate_disk(p.cell_hint[i], centre, r);
  const int home = disk.cell;
  p.cell_hint[i] = home;
  if (home < 0) {
    ++out.outside;
    out.counts.push_back(0);
    return;
  }
  const std::size_t first = out.cells.size();
  const CellLocator::NearFaces& near = disk.near;
  const double weight = 1.0 / static_cast<double>(samples_.size());
  if (near.count == 0) {
    // Wholly inside its cell (the common case in cells larger than a particle): every sample
    // point is there, no need to locate them.
    out.cells.push_back(home);
    out.weights.push_back(1.0);
  } else if (near.count == 1 && near.beyond[0] >= 0 && samples_.size() <= 64) {
    // Across one face into a cell that holds the rest of it (the common straddle): each point
    // in one of the two, by its side of the face. The cells in the order the points first
    // reach them, the weights summed point by point, as the general loop below does.
    const std::uint64_t beyond = locator_.beyond_the_face(disk, centre, r, samples_);
    const int n_beyond = std::popcount(beyond);
    const int n_home = static_cast<int>(samples_.size()) - n_beyond;
    const auto add = [&](int cell, int points) {
      if (points == 0) return;
      double w = 0;
      for (int k = 0; k < points; ++k) w += weight;
      out.cells.push_back(cell);
      out.weights.push_back(w);
    };
    if ((beyond & 1U) == 0) {
      add(home, n_home);
      add(near.beyond[0], n_beyond);
    } else {
      add(near.beyond[0], n_beyond);
      add(home, n_home);
    }
  } else {
    for (const Vec2& s : samples_) {
      int cell = locator_.locate_near(home, near, centre + r * s);
      if (cell < 0) cell = home;  // pressed into a wall: counts where its centre is
      std::size_t k = first;
      while (k < out.cells.size() && out.cells[k] != cell) ++k;
      if (k == out.cells.size()) {
        out.cells.push_back(cell);
        out.weights.push_back(0.0);
      }
      out.weights[k] += weight;
    }
  }
  out.counts.push_back(static_cast<std::uint32_t>(out.cells.size() - first));
}

namespace {
// Particles per block of the share work: blocks are what a late thread can take over, and a
// block's particles keep their order, so the result does not depend on who does which.
constexpr std::size_t kBlock = 1024;
}  // namespace

void VoidFraction::compute(const dem::ParticleStore2& p) {
  begin(p);
#pragma omp parallel if (p.size() >= 2 * kBlock)
  share_work();
  finish();
}

void VoidFraction::begin(const dem::ParticleStore2& p) {
  const std::size_t n = p.size();
  // A store filled other than by add() has no hints yet.
  if (p.cell_hint.size() != n) p.cell_hint.assign(n, -1);
  chunks_.resize((n + kBlock - 1) / kBlock);
  particles_ = &p;
  queue_->start(chunks_.size());
}

void VoidFraction::share_work() {
  const dem::ParticleStore2& p = *particles_;
  const std::size_t n = p.size();
  queue_->take([&](std::size_t b) {
    Chunk& chunk = chunks_[b];
    chunk.cells.clear();
    chunk.weights.clear();
    chunk.counts.clear();
    chunk.outside = 0;
    const std::size_t end = std::min(n, (b + 1) * kBlock);
    for (std::size_t i = b * kBlock; i < end; ++i) shares_of(p, i, chunk);
  });
}

void VoidFraction::finish() {
  const dem::ParticleStore2& p = *particles_;
  const std::size_t n = p.size();
  queue_->wait();  // the blocks other threads still hold: a block is some 0.2 ms of work
  outside_ = 0;
  shares_.offsets.assign(1, 0);
  shares_.cells.clear();
  shares_.weights.clear();
  for (const Chunk& chunk : chunks_) {
    outside_ += chunk.outside;
    for (std::uint32_t count : chunk.counts) {
      shares_.offsets.push_back(shares_.offsets.back() + count);
    }
    shares_.cells.insert(shares_.cells.end(), chunk.cells.begin(), chunk.cells.end());
    shares_.weights.insert(shares_.weights.end(), chunk.weights.begin(), chunk.weights.end());
  }
  std::fill(solids_volume_.begin(), solids_volume_.end(), 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = p.radius[i];
    const double volume = 4.0 / 3.0 * std::numbers::pi * r * r * r;
    for (std::uint32_t k = shares_.offsets[i]; k < shares_.offsets[i + 1]; ++k) {
      solids_volume_[static_cast<std::size_t>(shares_.cells[k])] += shares_.weights[k] * volume;
    }
  }
  if (smoothing_) {
    // The solids fraction is the density that diffuses; back to volumes after.
    const double depth = settings_.depth;
    for (int c = 0; c < mesh_.n_cells(); ++c) solids_volume_[c] /= mesh_.cell_volumes[c] * depth;
    smoothing_->smooth(solids_volume_, smoothing_work_);
    for (int c = 0; c < mesh_.n_cells(); ++c) solids_volume_[c] *= mesh_.cell_volumes[c] * depth;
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
