#include "dem/dem_solver.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "core/parallel.hpp"

namespace ember::dem {
namespace {

// Fixed-size blocks for sums over particles: the result does not depend on the thread count.
constexpr std::size_t kSumBlock = 4096;
// Below this many items a loop runs on one thread: waking the team costs more than the work
// (and a few-particle test on an oversubscribed machine would spin for nothing).
constexpr std::ptrdiff_t kThreadedMin = 2048;

bool stop_requested(const std::atomic<bool>* stop) {
  return stop != nullptr && stop->load(std::memory_order_acquire);
}

// A body's moment of inertia about a point of its surface: I + m r^2.
double inertia_about_surface(double inertia, double mass, double radius) {
  return inertia + mass * radius * radius;
}

// The constants of a pair of bodies the contact law takes: m* = m1 m2 / (m1 + m2) and, with
// rolling resistance, I_r = I1 I2 / (I1 + I2) of their inertias about the contact point (Ai et
// al. 2011, Eq. 18).
ContactInput pair_constants(double m1, double m2, double i1, double i2, bool rolling) {
  ContactInput in{};
  in.effective_mass = m1 * m2 / (m1 + m2);
  in.rolling_inertia = rolling ? i1 * i2 / (i1 + i2) : 0.0;
  return in;
}

template <typename F>
double deterministic_sum(std::size_t n, F&& term) {
  const std::size_t blocks = (n + kSumBlock - 1) / kSumBlock;
  std::vector<double> partial(blocks, 0.0);
#pragma omp parallel for schedule(static) if (static_cast <std::ptrdiff_t>(n) >= kThreadedMin)
  for (std::size_t b = 0; b < blocks; ++b) {
    double s = 0;
    const std::size_t end = std::min(n, (b + 1) * kSumBlock);
    for (std::size_t i = b * kSumBlock; i < end; ++i) s += term(i);
    partial[b] = s;
  }
  double total = 0;
  for (double s : partial) total += s;
  return total;
}

// Wall candidates per particle that take part in the history hand-over between faces (a
// particle near a corner of the bed has a handful; more are still computed, without hand-over).
constexpr std::uint32_t kMaxWallCandidates = 32;

// Cell rows per band of the pair loop: any fixed number works (the results depend on it, not
// on the thread count); a few rows keep many bands for the threads to share.
constexpr std::size_t kBandRows = 2;

// Half stencil of the linked cells: besides the own cell (partners after i), four of the eight
// neighbours, so that each pair is listed once.
constexpr int kStencil[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};

// gcc compiles the batch law below once per vector width and picks one when the program
// loads: 2, 4 or 8 contacts at a time. They give the same bits (IEEE arithmetic lane by lane,
// no fused multiply-add: -ffp-contract=off for this file). clang cannot clone templates yet.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define EMBER_VECTOR_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define EMBER_VECTOR_CLONES
#endif

// The touching pairs of a stretch of the pair loop, column by column, so that the contact law
// runs over them as vector code (a contact's law depends on no other contact's). The history
// columns go in and come back updated; the loads come out. Kept on the stack of each thread.
struct ContactBatch {
  static constexpr std::uint32_t kCapacity = 128;  // 1 KB a column, 27 KB in all: in L1
  std::uint32_t size = 0;
  std::array<std::uint32_t, kCapacity> i, j, entry;  // the bodies and the list entry
  // Geometry and kinematics: d = x_j - x_i, |d|^2, the radii, velocities, spins, T_j - T_i.
  std::array<double, kCapacity> dx, dy, d2, ra, rb, vax, vay, wa, vbx, vby, wb, dtemp;
  std::array<double, kCapacity> tx, ty, roll;  // delta_t and alpha (Eqs. 6, 7)
  // The pair's constants, where the bed has more than one kind of pair.
  std::array<double, kCapacity> effective_mass, rolling_inertia, eta_n, eta_t, eta_r;
  // On the first body (the second takes minus the force and heat): F_n + F_t, the torques
  // (Eq. 12 with the rolling torque of Eq. 7) and the conducted heat (Eqs. 14-15).
  std::array<double, kCapacity> fx, fy, torque_a, torque_b, heat;
};

// The contact law over a batch: for each pair the arithmetic of the one-contact loop, in the
// same order (the same bits). `pair` and `eta_pair` serve every contact of a bed of one kind.
template <bool OneKind, typename Law>
EMBER_VECTOR_CLONES void contact_batch(const Law& law, ContactBatch& b, const ContactInput& pair,
                                       const ContactDamping& eta_pair, double dt, double two_k) {
  const std::uint32_t n = b.size;
#pragma GCC ivdep
  for (std::uint32_t c = 0; c < n; ++c) {
    const double d2 = b.d2[c];
    const double dist = std::sqrt(d2);
    const double inv_dist = 1.0 / dist;
    const Vec2 nrm = inv_dist * Vec2{{b.dx[c], b.dy[c]}};
    const double ra = b.ra[c];
    const double rb = b.rb[c];
    // Eq. 12: L is the distance from each centre to the plane of the contact circle.
    const double li = 0.5 * (d2 + ra * ra - rb * rb) * inv_dist;
    const double lj = dist - li;
    ContactInput in;
    in.normal = nrm;
    in.overlap = (ra + rb) - dist;
    in.relative_velocity = (Vec2{{b.vax[c], b.vay[c]}} + cross(b.wa[c], li * nrm)) -
                           (Vec2{{b.vbx[c], b.vby[c]}} + cross(b.wb[c], -lj * nrm));
    in.relative_omega = b.wa[c] - b.wb[c];
    ContactDamping eta = eta_pair;
    in.effective_mass = pair.effective_mass;
    in.rolling_inertia = pair.rolling_inertia;
    if constexpr (!OneKind) {
      in.effective_mass = b.effective_mass[c];
      in.rolling_inertia = b.rolling_inertia[c];
      eta = {b.eta_n[c], b.eta_t[c], b.eta_r[c]};
    }
    in.time_step = dt;
    ContactHistory h{{{b.tx[c], b.ty[c]}}, b.roll[c]};
    const ContactOutput out = law(in, eta, h);
    b.tx[c] = h.tangential_displacement[0];
    b.ty[c] = h.tangential_displacement[1];
    b.roll[c] = h.rolling_angle;
    const Vec2 fc = out.normal_force + out.tangential_force;
    // Eq. 12 for each body (arm L times n x F_t), plus the rolling torque of Eq. 7.
    const double nxft = cross(nrm, out.tangential_force);
    b.fx[c] = fc[0];
    b.fy[c] = fc[1];
    b.torque_a[c] = li * nxft + out.rolling_torque;
    b.torque_b[c] = lj * nxft - out.rolling_torque;
    // Eqs. 14-15: H = 2 a k with a the radius of the circle where the spheres intersect.
    const double a2 = std::max(ra * ra - li * li, 0.0);
    b.heat[c] = two_k * std::sqrt(a2) * b.dtemp[c];
  }
}

// The particle arrays the drift reads and writes.
struct Drift {
  const double *mass, *inertia, *force_x, *force_y, *torque, *x_ref, *y_ref, *radius, *temperature;
  const std::uint8_t* held;  // null: none held
  double *x, *y, *vx, *vy, *omega;
};

// The first half kick of velocity Verlet and the drift for particles [begin, end) (held ones stay),
// the pair loop's copy of each particle (`packed`, made while its motion is in registers: a
// helper reading the arrays back cost 1-1.5% of the DEM) and its zeroed load record. Returns
// the largest squared displacement since the last rebuild and whether the particles are all
// of the first one's kind (mass, inertia, radius). Vector code, as end_of_step.
template <bool Held, typename Packed, typename LoadRecord>
void half_kick_and_drift(std::ptrdiff_t begin, std::ptrdiff_t end, const Drift& a, double dt,
                         Packed* packed, LoadRecord* load, double& max_d2, bool& one_kind) {
  // The arrays as local pointers: read through `a` inside the loop they are loaded again after
  // every store (gcc cannot tell that a store leaves them alone), and the loop stays scalar.
  const double* mass = a.mass;
  const double* inertia = a.inertia;
  const double* force_x = a.force_x;
  const double* force_y = a.force_y;
  const double* torque = a.torque;
  const double* x_ref = a.x_ref;
  const double* y_ref = a.y_ref;
  const double* radius = a.radius;
  const double* temperature = a.temperature;
  const std::uint8_t* held = a.held;
  double* x = a.x;
  double* y = a.y;
  double* vx = a.vx;
  double* vy = a.vy;
  double* omega = a.omega;
  const bool any = end > begin;  // the kind of particle 0, read only when there is one
  const double m0 = any ? mass[0] : 0, inertia0 = any ? inertia[0] : 0;
  const double r0 = any ? radius[0] : 0;
  double largest = 0;
  int other_kinds = 0;
#pragma omp simd reduction(max : largest) reduction(| : other_kinds)
  for (std::ptrdiff_t i = begin; i < end; ++i) {
    const double h = 0.5 * dt / mass[i];
    double vx_new = vx[i] + h * force_x[i];
    double vy_new = vy[i] + h * force_y[i];
    double omega_new = omega[i] + 0.5 * dt * torque[i] / inertia[i];
    double x_new = x[i] + dt * vx_new;
    double y_new = y[i] + dt * vy_new;
    const double dx = x_new - x_ref[i];
    const double dy = y_new - y_ref[i];
    double d2 = dx * dx + dy * dy;
    if constexpr (Held) {
      const bool moves = held[i] == 0;
      vx_new = moves ? vx_new : vx[i];
      vy_new = moves ? vy_new : vy[i];
      omega_new = moves ? omega_new : omega[i];
      x_new = moves ? x_new : x[i];
      y_new = moves ? y_new : y[i];
      d2 = moves ? d2 : 0.0;
    }
    largest = std::max(largest, d2);
    x[i] = x_new;
    y[i] = y_new;
    vx[i] = vx_new;
    vy[i] = vy_new;
    omega[i] = omega_new;
    packed[i] = {x_new, y_new, vx_new, vy_new, omega_new, radius[i], mass[i], temperature[i]};
    load[i] = {};
    other_kinds |= static_cast<int>(mass[i] != m0 || inertia[i] != inertia0 || radius[i] != r0);
  }
  max_d2 = largest;
  one_kind = other_kinds == 0;
}

// The particle arrays the end of a step reads and writes.
struct EndOfStep {
  const double *mass, *inertia, *heat_capacity, *external_x, *external_y, *external_heat;
  const std::uint8_t* held;  // null: none held
  double *force_x, *force_y, *torque, *heat_rate, *temperature, *vx, *vy, *omega;
};

// Gravity and the loads from the gas added to the contacts' (Eq. 1), then, with Kick, the
// second half kick of velocity Verlet and explicit Euler for Eq. 13 (held particles too), for
// particles [begin, end). Vector code: the arrays are distinct, a held particle is a select.
template <bool Kick, bool Held, typename LoadRecord>
void end_of_step(std::ptrdiff_t begin, std::ptrdiff_t end, const LoadRecord* load,
                 const EndOfStep& a, double dt, const Vec2& g) {
  // The arrays as local pointers, as in half_kick_and_drift (or the loop stays scalar).
  const double* mass = a.mass;
  const double* inertia = a.inertia;
  const double* heat_capacity = a.heat_capacity;
  const double* external_x = a.external_x;
  const double* external_y = a.external_y;
  const double* external_heat = a.external_heat;
  const std::uint8_t* held = a.held;
  double* force_x = a.force_x;
  double* force_y = a.force_y;
  double* torque_out = a.torque;
  double* heat_out = a.heat_rate;
  double* temperature = a.temperature;
  double* vx = a.vx;
  double* vy = a.vy;
  double* omega = a.omega;
  const double gx = g[0], gy = g[1];
#pragma omp simd
  for (std::ptrdiff_t i = begin; i < end; ++i) {
    const double torque = load[i].torque, heat = load[i].heat;
    const double fx = load[i].fx + mass[i] * gx + external_x[i];
    const double fy = load[i].fy + mass[i] * gy + external_y[i];
    force_x[i] = fx;
    force_y[i] = fy;
    torque_out[i] = torque;
    heat_out[i] = heat;
    if constexpr (Kick) {
      temperature[i] += dt * (heat + external_heat[i]) / heat_capacity[i];
      const double h = 0.5 * dt / mass[i];
      double vx_new = vx[i] + h * fx;
      double vy_new = vy[i] + h * fy;
      double omega_new = omega[i] + 0.5 * dt * torque / inertia[i];
      if constexpr (Held) {
        const bool moves = held[i] == 0;
        vx_new = moves ? vx_new : vx[i];
        vy_new = moves ? vy_new : vy[i];
        omega_new = moves ? omega_new : omega[i];
      }
      vx[i] = vx_new;
      vy[i] = vy_new;
      omega[i] = omega_new;
    }
  }
}

// A thread's list under construction. The visitor reserves room for a run of candidates, then
// writes each one and keeps it only if it passes: no branch on the test, which goes either way
// at random for a particle's neighbours (a mispredicted branch per candidate was a third of the
// list build).
class ListWriter {
 public:
  explicit ListWriter(std::vector<std::uint32_t>& buffer) : buffer_(buffer) {}
  void reserve(std::size_t more) {
    if (size_ + more > buffer_.size()) buffer_.resize(std::max(2 * buffer_.size(), size_ + more));
    data_ = buffer_.data();
  }
  // After reserve(): room for this candidate is there.
  void keep_if(bool keep, std::uint32_t value) {
    data_[size_] = value;
    size_ += keep ? 1 : 0;
  }
  [[nodiscard]] std::size_t size() const { return size_; }

 private:
  std::vector<std::uint32_t>& buffer_;
  std::uint32_t* data_ = nullptr;
  std::size_t size_ = 0;
};

// Per-particle lists in CSR form: visit(i, out) writes the items of particle i to the
// ListWriter `out`, in order. Each thread lists a contiguous range of particles into a buffer
// of its own (one pass over the candidates, no locks), and the buffers are joined in order: the
// lists come out the same whatever the thread count.
template <typename Visit>
void fill_lists(std::size_t n, const Visit& visit, std::vector<std::uint32_t>& offsets,
                std::vector<std::uint32_t>& values,
                std::vector<std::vector<std::uint32_t>>& buffers) {
  offsets.resize(n + 1);
  offsets[0] = 0;
#pragma omp parallel if (static_cast <std::ptrdiff_t>(n) >= kThreadedMin)
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    const auto nt = static_cast<std::size_t>(omp_get_num_threads());
#pragma omp single
    if (buffers.size() < nt) buffers.resize(nt);
    std::vector<std::uint32_t>& own = buffers[t];
    ListWriter out(own);
    const auto [begin, end] = thread_range(n);
    for (std::size_t i = begin; i < end; ++i) {
      visit(i, out);
      offsets[i + 1] = static_cast<std::uint32_t>(out.size());  // from the buffer's start
    }
    own.resize(out.size());
#pragma omp barrier
#pragma omp single
    {
      std::size_t total = 0;
      for (std::size_t k = 0; k < nt; ++k) total += buffers[k].size();
      values.resize(total);
    }
    std::size_t base = 0;
    for (std::size_t k = 0; k < t; ++k) base += buffers[k].size();
    for (std::size_t i = begin; i < end; ++i) offsets[i + 1] += static_cast<std::uint32_t>(base);
    std::copy(own.begin(), own.end(), values.begin() + static_cast<std::ptrdiff_t>(base));
  }
}

// History records <-> the column arrays of DemSolver::ContactHistories.
template <typename Record>
void to_columns(const std::vector<Record>& records, std::vector<std::int64_t>& a,
                std::vector<std::int64_t>& b, std::vector<double>& tx, std::vector<double>& ty,
                std::vector<double>& roll) {
  for (const Record& r : records) {
    a.push_back(r.a);
    b.push_back(r.b);
    tx.push_back(r.tx);
    ty.push_back(r.ty);
    roll.push_back(r.roll);
  }
}

template <typename Record>
void from_columns(const std::vector<std::int64_t>& a, const std::vector<std::int64_t>& b,
                  const std::vector<double>& tx, const std::vector<double>& ty,
                  const std::vector<double>& roll, std::vector<Record>& records) {
  records.clear();
  for (std::size_t k = 0; k < a.size(); ++k) records.push_back({a[k], b[k], tx[k], ty[k], roll[k]});
}

}  // namespace

double largest_stable_time_step(double lightest_mass, double normal_stiffness) {
  // Eq. 36 with T_s = 2 pi sqrt(m / k_n).
  return 0.1 * 2.0 * std::numbers::pi * std::sqrt(lightest_mass / normal_stiffness);
}

DemSolver::DemSolver(const DemSettings& settings, ContactModel law, WallSet walls,
                     ParticleStore2 particles, double start_time, const ContactHistories* resume)
    : settings_(settings),
      law_(law),
      walls_(std::move(walls)),
      p_(std::move(particles)),
      time_(start_time) {
  if (settings_.time_step <= 0) throw Error("DEM time step must be positive");
  double r_max = 0;
  for (double r : p_.radius) r_max = std::max(r_max, r);
  if (settings_.cell_size < 2 * r_max + settings_.skin) {
    throw Error(
        fmt::format("DEM cell size {} m is smaller than the largest diameter plus the skin "
                    "({} m)",
                    settings_.cell_size, 2 * r_max + settings_.skin));
  }

  // Grid over the walls, with one cell of margin; over the particles only where there are no
  // walls (tests). It must not depend on where the particles are when a run resumes, or the
  // cells, the sort and the sums would differ from the run that saved.
  Vec2 lo, hi;
  walls_.bounds(lo, hi);
  for (std::size_t i = 0; walls_.vertices.empty() && i < p_.size(); ++i) {
    for (int k = 0; k < 2; ++k) {
      lo[k] = std::min(lo[k], p_.x[k][i] - p_.radius[i]);
      hi[k] = std::max(hi[k], p_.x[k][i] + p_.radius[i]);
    }
  }
  double amplitude = 0;
  for (const auto& w : walls_.walls) amplitude = std::max(amplitude, norm(w.oscillation_amplitude));
  const double h = settings_.cell_size;
  for (int k = 0; k < 2; ++k) {
    lo[k] -= h + amplitude;
    hi[k] += h + amplitude;
  }
  grid_lo_ = lo;
  nx_ = std::max(1, static_cast<int>(std::ceil((hi[0] - lo[0]) / h)));
  ny_ = std::max(1, static_cast<int>(std::ceil((hi[1] - lo[1]) / h)));
  grid_hi_ = {{lo[0] + nx_ * h, lo[1] + ny_ * h}};

  // Map each wall feature to the DEM cells it can reach (the wall side of the paper's search).
  max_wall_reach_ = r_max + settings_.skin + amplitude;
  const std::size_t ncells = static_cast<std::size_t>(nx_) * ny_;
  std::vector<std::vector<std::uint32_t>> per_cell(ncells);
  const auto ns = static_cast<std::uint32_t>(walls_.segments.size());
  for (std::uint32_t f = 0; f < walls_.feature_count(); ++f) {
    Vec2 a, b;
    if (f < ns) {
      a = walls_.vertices[walls_.segments[f][0]];
      b = walls_.vertices[walls_.segments[f][1]];
    } else {
      a = b = walls_.vertices[f - ns];
    }
    const int i0 =
        std::max(0, static_cast<int>((std::min(a[0], b[0]) - max_wall_reach_ - lo[0]) / h));
    const int i1 =
        std::min(nx_ - 1, static_cast<int>((std::max(a[0], b[0]) + max_wall_reach_ - lo[0]) / h));
    const int j0 =
        std::max(0, static_cast<int>((std::min(a[1], b[1]) - max_wall_reach_ - lo[1]) / h));
    const int j1 =
        std::min(ny_ - 1, static_cast<int>((std::max(a[1], b[1]) + max_wall_reach_ - lo[1]) / h));
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        // Keep the cell only if the feature passes within reach of the cell's box.
        const Vec2 centre{{lo[0] + (i + 0.5) * h, lo[1] + (j + 0.5) * h}};
        if (distance_to_segment(a, b, centre) <= max_wall_reach_ + h * std::numbers::sqrt2 / 2) {
          per_cell[static_cast<std::size_t>(j) * nx_ + i].push_back(f);
        }
      }
    }
  }
  wall_cell_offsets_.assign(ncells + 1, 0);
  for (std::size_t c = 0; c < ncells; ++c) {
    wall_cell_offsets_[c + 1] =
        wall_cell_offsets_[c] + static_cast<std::uint32_t>(per_cell[c].size());
  }
  wall_cell_features_.reserve(wall_cell_offsets_[ncells]);
  for (const auto& list : per_cell) {
    wall_cell_features_.insert(wall_cell_features_.end(), list.begin(), list.end());
  }

  const std::size_t nw = walls_.walls.size();
  wall_shift_.assign(nw, {});
  wall_velocity_.assign(nw, {});
  wall_shift_ref_.assign(nw, {});
  wall_heat_rate_.assign(nw, 0.0);
  feature_heat_rate_.assign(walls_.feature_count(), 0.0);
  update_walls(time_);
  if (resume != nullptr) {
    // The loads are the saved ones; the lists are built at the first step, after its drift,
    // where the saved run built them too (it was asked to by particles_changed() when it saved):
    // the two runs then go on bit for bit.
    restore_histories(*resume);
    rebuild_needed_ = true;
    for (int k = 0; k < 2; ++k) x_ref_[k] = p_.x[k];
  } else {
    rebuild();
    compute_loads();
  }
}

void DemSolver::particles_changed() { rebuild_needed_ = true; }

void DemSolver::update_walls(double t) {
  for (std::size_t w = 0; w < walls_.walls.size(); ++w) {
    wall_shift_[w] = walls_.walls[w].displacement(t);
    wall_velocity_[w] = walls_.walls[w].velocity(t);
  }
}

double DemSolver::kinetic_energy() const {
  return deterministic_sum(p_.size(), [this](std::size_t i) {
    const double v2 = p_.v[0][i] * p_.v[0][i] + p_.v[1][i] * p_.v[1][i];
    return 0.5 * p_.mass[i] * v2 + 0.5 * p_.inertia[i] * p_.omega[i] * p_.omega[i];
  });
}

bool DemSolver::step(const std::atomic<bool>* stop) {
  bool progressed = false;
  if (!step_pending_) {
    drift();
    step_pending_ = true;
    progressed = true;
  }
  // Loads at the new positions, with the second half kick and Eq. 13 for the temperature
  // done particle by particle as soon as its loads are summed.
  if (!compute_loads(true, stop, progressed)) return false;
  step_pending_ = false;
  return true;
}

void DemSolver::drift() {
  const double dt = settings_.time_step;
  const auto n = static_cast<std::ptrdiff_t>(p_.size());
  const bool any_frozen = !frozen.empty();
  double* x = p_.x[0].data();
  double* y = p_.x[1].data();
  double* vx = p_.v[0].data();
  double* vy = p_.v[1].data();
  double* w = p_.omega.data();
  const double* fx = p_.force[0].data();
  const double* fy = p_.force[1].data();
  const double* tq = p_.torque.data();
  const double* m = p_.mass.data();
  const double* inertia = p_.inertia.data();
  packed_.resize(p_.size());
  load_.resize(p_.size());

  // Half kick and drift; the largest displacement since the last rebuild decides the next one.
  // The pair loop's copy of each particle is made here, where its motion is in registers
  // (compute_loads would read the arrays again), unless a rebuild re-sorts them after.
  const Drift arrays{m,
                     inertia,
                     fx,
                     fy,
                     tq,
                     x_ref_[0].data(),
                     x_ref_[1].data(),
                     p_.radius.data(),
                     p_.temperature.data(),
                     any_frozen ? frozen.data() : nullptr,
                     x,
                     y,
                     vx,
                     vy,
                     w};
  double max_d2 = 0;
  bool one_kind = true;
  const auto kick_and_drift = [&](std::ptrdiff_t begin, std::ptrdiff_t end, double& d2,
                                  bool& kind) {
    if (any_frozen) {
      half_kick_and_drift<true>(begin, end, arrays, dt, packed_.data(), load_.data(), d2, kind);
    } else {
      half_kick_and_drift<false>(begin, end, arrays, dt, packed_.data(), load_.data(), d2, kind);
    }
  };
  // A range of particles per thread of the team (each particle's arithmetic its own: any split
  // gives the same bits), or all inline where the team would be one thread (core/parallel.hpp).
  if (n >= kThreadedMin && team_would_share()) {
#pragma omp parallel reduction(max : max_d2) reduction(&& : one_kind)
    {
      const auto [first, last] = thread_range(n);
      kick_and_drift(first, last, max_d2, one_kind);
    }
  } else {
    kick_and_drift(0, n, max_d2, one_kind);
  }
  packed_current_ = true;
  one_pair_kind_ = one_kind;

  time_ += dt;
  ++step_count_;
  update_walls(time_);
  double max_wall = 0;
  for (std::size_t k = 0; k < wall_shift_.size(); ++k) {
    max_wall = std::max(max_wall, norm(wall_shift_[k] - wall_shift_ref_[k]));
  }
  if (rebuild_needed_ || std::sqrt(max_d2) + max_wall > 0.5 * settings_.skin) {
    rebuild();
    packed_current_ = false;  // the particles are in another order now
  }
}

void DemSolver::rebuild() {
  // Keep the histories of the pairs in contact so that they survive the re-sort: the lists
  // themselves when the particles are those they were built for (the common case), else
  // records keyed by particle ids (after set_contact_histories() they are already there).
  const bool carry = !histories_pending_ && !nbr_offsets_.empty() && list_ids_ == p_.id;
  if (carry) {
    old_lists_.nbr_offsets.swap(nbr_offsets_);
    old_lists_.nbr_partner.swap(nbr_partner_);
    old_lists_.nbr_tx.swap(nbr_tx_);
    old_lists_.nbr_ty.swap(nbr_ty_);
    old_lists_.nbr_roll.swap(nbr_roll_);
    old_lists_.wall_offsets.swap(wall_offsets_);
    old_lists_.wall_feature.swap(wall_feature_);
    old_lists_.wall_tx.swap(wall_tx_);
    old_lists_.wall_ty.swap(wall_ty_);
    old_lists_.wall_roll.swap(wall_roll_);
  } else if (!histories_pending_) {
    collect_histories(old_pairs_, old_walls_);
  }
  histories_pending_ = false;

  sort_particles_by_cell();
  build_neighbour_list();
  build_wall_candidates();
  if (carry) {
    carry_histories();
  } else {
    restore_histories_by_id();
  }
  list_ids_ = p_.id;

  for (int k = 0; k < 2; ++k) x_ref_[k] = p_.x[k];
  wall_shift_ref_ = wall_shift_;
  rebuild_needed_ = false;
  ++stats_.rebuilds;
}

void DemSolver::carry_histories() {
  // Particle i was particle order_[i] of the old lists. A pair is listed once, under either of
  // its particles: looked for under the new first body, then under the partner (the history
  // then in the other frame: delta_t and alpha change sign, as they do between the two bodies).
  // The same values, to the bit, as the records keyed by ids.
  const Lists& old = old_lists_;
  const auto np = static_cast<std::ptrdiff_t>(p_.size());
  const auto nonzero = [](double tx, double ty, double roll) {
    return tx != 0 || ty != 0 || roll != 0;
  };
#pragma omp parallel for schedule(static) if (np >= kThreadedMin)
  for (std::ptrdiff_t i = 0; i < np; ++i) {
    const std::uint32_t oi = order_[i];
    for (std::uint32_t k = nbr_offsets_[i]; k < nbr_offsets_[i + 1]; ++k) {
      const std::uint32_t oj = order_[nbr_partner_[k]];
      bool found = false;
      for (std::uint32_t e = old.nbr_offsets[oi]; e < old.nbr_offsets[oi + 1]; ++e) {
        if (old.nbr_partner[e] != oj) continue;
        if (nonzero(old.nbr_tx[e], old.nbr_ty[e], old.nbr_roll[e])) {
          nbr_tx_[k] = old.nbr_tx[e];
          nbr_ty_[k] = old.nbr_ty[e];
          nbr_roll_[k] = old.nbr_roll[e];
        }
        found = true;
        break;
      }
      if (found) continue;
      for (std::uint32_t e = old.nbr_offsets[oj]; e < old.nbr_offsets[oj + 1]; ++e) {
        if (old.nbr_partner[e] != oi) continue;
        if (nonzero(old.nbr_tx[e], old.nbr_ty[e], old.nbr_roll[e])) {
          nbr_tx_[k] = -old.nbr_tx[e];
          nbr_ty_[k] = -old.nbr_ty[e];
          nbr_roll_[k] = -old.nbr_roll[e];
        }
        break;
      }
    }
    for (std::uint32_t k = wall_offsets_[i]; k < wall_offsets_[i + 1]; ++k) {
      for (std::uint32_t e = old.wall_offsets[oi]; e < old.wall_offsets[oi + 1]; ++e) {
        if (old.wall_feature[e] != wall_feature_[k]) continue;
        if (nonzero(old.wall_tx[e], old.wall_ty[e], old.wall_roll[e])) {
          wall_tx_[k] = old.wall_tx[e];
          wall_ty_[k] = old.wall_ty[e];
          wall_roll_[k] = old.wall_roll[e];
        }
        break;
      }
    }
  }
}

void DemSolver::restore_histories_by_id() {
  const auto np = static_cast<std::ptrdiff_t>(p_.size());
#pragma omp parallel for schedule(static) if (np >= kThreadedMin)
  for (std::ptrdiff_t i = 0; i < np; ++i) {
    if (!old_pairs_.empty()) {
      for (std::uint32_t k = nbr_offsets_[i]; k < nbr_offsets_[i + 1]; ++k) {
        const std::int64_t a = p_.id[i];
        const std::int64_t b = p_.id[nbr_partner_[k]];
        const PairRecord key{std::min(a, b), std::max(a, b), 0, 0, 0};
        const auto it = std::lower_bound(old_pairs_.begin(), old_pairs_.end(), key);
        if (it != old_pairs_.end() && it->a == key.a && it->b == key.b) {
          const double s = a < b ? 1.0 : -1.0;
          nbr_tx_[k] = s * it->tx;
          nbr_ty_[k] = s * it->ty;
          nbr_roll_[k] = s * it->roll;
        }
      }
    }
    if (!old_walls_.empty()) {
      for (std::uint32_t k = wall_offsets_[i]; k < wall_offsets_[i + 1]; ++k) {
        const PairRecord key{p_.id[i], wall_feature_[k], 0, 0, 0};
        const auto it = std::lower_bound(old_walls_.begin(), old_walls_.end(), key);
        if (it != old_walls_.end() && it->a == key.a && it->b == key.b) {
          wall_tx_[k] = it->tx;
          wall_ty_[k] = it->ty;
          wall_roll_[k] = it->roll;
        }
      }
    }
  }
}

void DemSolver::collect_histories(std::vector<PairRecord>& pairs,
                                  std::vector<PairRecord>& walls) const {
  // The smaller id first, the history in its frame.
  const std::size_t n = p_.size();
  pairs.clear();
  walls.clear();
  if (nbr_offsets_.empty()) return;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint32_t k = nbr_offsets_[i]; k < nbr_offsets_[i + 1]; ++k) {
      if (nbr_tx_[k] == 0 && nbr_ty_[k] == 0 && nbr_roll_[k] == 0) continue;
      const std::int64_t a = p_.id[i];
      const std::int64_t b = p_.id[nbr_partner_[k]];
      const double s = a < b ? 1.0 : -1.0;
      pairs.push_back(
          {std::min(a, b), std::max(a, b), s * nbr_tx_[k], s * nbr_ty_[k], s * nbr_roll_[k]});
    }
    for (std::uint32_t k = wall_offsets_[i]; k < wall_offsets_[i + 1]; ++k) {
      if (wall_tx_[k] == 0 && wall_ty_[k] == 0 && wall_roll_[k] == 0) continue;
      walls.push_back({p_.id[i], wall_feature_[k], wall_tx_[k], wall_ty_[k], wall_roll_[k]});
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::sort(walls.begin(), walls.end());
}

DemSolver::ContactHistories DemSolver::contact_histories() const {
  if (step_pending_) {
    throw Error("DEM: the contact histories asked for in the middle of a step (finish it first)");
  }
  std::vector<PairRecord> pairs, walls;
  if (histories_pending_) {
    pairs = old_pairs_;  // restored, not yet applied to a list
    walls = old_walls_;
  } else {
    collect_histories(pairs, walls);
  }
  ContactHistories h;
  to_columns(pairs, h.pair_first, h.pair_second, h.pair_tx, h.pair_ty, h.pair_roll);
  to_columns(walls, h.wall_particle, h.wall_feature, h.wall_tx, h.wall_ty, h.wall_roll);
  return h;
}

void DemSolver::restore_histories(const ContactHistories& h) {
  from_columns(h.pair_first, h.pair_second, h.pair_tx, h.pair_ty, h.pair_roll, old_pairs_);
  from_columns(h.wall_particle, h.wall_feature, h.wall_tx, h.wall_ty, h.wall_roll, old_walls_);
  std::sort(old_pairs_.begin(), old_pairs_.end());
  std::sort(old_walls_.begin(), old_walls_.end());
  histories_pending_ = true;
}

void DemSolver::sort_particles_by_cell() {
  const std::size_t n = p_.size();
  const double h = settings_.cell_size;
  particle_cell_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double px = p_.x[0][i];
    const double py = p_.x[1][i];
    if (!(px >= grid_lo_[0] && px < grid_hi_[0] && py >= grid_lo_[1] && py < grid_hi_[1])) {
      throw RunError(fmt::format(
          "particle {} left the domain at t = {:.6g} s (step {}): position ({:.6g}, {:.6g}) m, "
          "velocity ({:.6g}, {:.6g}) m/s; likely causes: a time step too large for the stiffness, "
          "or a gap in the walls",
          p_.id[i], time_, step_count_, px, py, p_.v[0][i], p_.v[1][i]));
    }
    const auto cx = static_cast<std::uint32_t>((px - grid_lo_[0]) / h);
    const auto cy = static_cast<std::uint32_t>((py - grid_lo_[1]) / h);
    particle_cell_[i] = cy * static_cast<std::uint32_t>(nx_) + cx;
  }
  // Counting sort by cell: stable, so the order within a cell is deterministic.
  const std::size_t ncells = static_cast<std::size_t>(nx_) * ny_;
  cell_start_.assign(ncells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++cell_start_[particle_cell_[i] + 1];
  for (std::size_t c = 0; c < ncells; ++c) cell_start_[c + 1] += cell_start_[c];
  order_.resize(n);
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    order_[fill[particle_cell_[i]]++] = static_cast<std::uint32_t>(i);
  p_.permute(order_);
  if (!frozen.empty()) {
    std::vector<std::uint8_t> f(n);
    for (std::size_t i = 0; i < n; ++i) f[i] = frozen[order_[i]];
    frozen.swap(f);
  }
  std::vector<std::uint32_t> cells(n);
  for (std::size_t i = 0; i < n; ++i) cells[i] = particle_cell_[order_[i]];
  particle_cell_.swap(cells);
}

void DemSolver::build_neighbour_list() {
  const std::size_t n = p_.size();
  const double skin = settings_.skin;
  const double* x = p_.x[0].data();
  const double* y = p_.x[1].data();
  const double* r = p_.radius.data();

  auto visit = [&](std::size_t i, ListWriter& out) {
    const std::uint32_t c = particle_cell_[i];
    const int cx = static_cast<int>(c % static_cast<std::uint32_t>(nx_));
    const int cy = static_cast<int>(c / static_cast<std::uint32_t>(nx_));
    const double xi = x[i], yi = y[i], ri = r[i];
    auto scan = [&](std::uint32_t begin, std::uint32_t end) {
      out.reserve(end - begin);
      for (std::uint32_t j = begin; j < end; ++j) {
        const double dx = x[j] - xi;
        const double dy = y[j] - yi;
        const double cut = ri + r[j] + skin;
        out.keep_if(dx * dx + dy * dy < cut * cut, j);
      }
    };
    scan(static_cast<std::uint32_t>(i) + 1, cell_start_[c + 1]);
    for (const auto& s : kStencil) {
      const int ox = cx + s[0];
      const int oy = cy + s[1];
      if (ox < 0 || ox >= nx_ || oy < 0 || oy >= ny_) continue;
      const std::size_t o = static_cast<std::size_t>(oy) * nx_ + ox;
      scan(cell_start_[o], cell_start_[o + 1]);
    }
  };

  fill_lists(n, visit, nbr_offsets_, nbr_partner_, list_buffers_);
  const std::size_t entries = nbr_partner_.size();
  for (auto* a : {&nbr_tx_, &nbr_ty_, &nbr_roll_}) a->assign(entries, 0.0);

  // Bands of kBandRows cell rows, as particle ranges (see compute_loads_with).
  const auto rows = static_cast<std::size_t>(ny_);
  const std::size_t bands = (rows + kBandRows - 1) / kBandRows;
  band_start_.resize(bands + 1);
  for (std::size_t b = 0; b < bands; ++b) {
    band_start_[b] = cell_start_[b * kBandRows * static_cast<std::size_t>(nx_)];
  }
  band_start_[bands] = static_cast<std::uint32_t>(n);

  stats_.neighbour_pairs = static_cast<std::int64_t>(entries);
}

void DemSolver::build_wall_candidates() {
  const std::size_t n = p_.size();
  const auto ns = static_cast<std::uint32_t>(walls_.segments.size());
  auto visit = [&](std::size_t i, ListWriter& out) {
    const Vec2 pos = p_.position(i);
    const double reach = p_.radius[i] + settings_.skin;
    const std::uint32_t c = particle_cell_[i];
    out.reserve(wall_cell_offsets_[c + 1] - wall_cell_offsets_[c]);
    for (std::uint32_t k = wall_cell_offsets_[c]; k < wall_cell_offsets_[c + 1]; ++k) {
      const std::uint32_t f = wall_cell_features_[k];
      const Vec2 shift = wall_shift_[walls_.feature_wall(f)];
      double d;
      if (f < ns) {
        d = distance_to_segment(walls_.vertices[walls_.segments[f][0]] + shift,
                                walls_.vertices[walls_.segments[f][1]] + shift, pos);
      } else {
        d = norm(walls_.vertices[f - ns] + shift - pos);
      }
      out.keep_if(d < reach, f);
    }
  };
  fill_lists(n, visit, wall_offsets_, wall_feature_, list_buffers_);
  for (auto* a : {&wall_tx_, &wall_ty_, &wall_roll_, &wall_heat_}) {
    a->assign(wall_feature_.size(), 0.0);
  }
  wall_particles_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (wall_offsets_[i + 1] > wall_offsets_[i])
      wall_particles_.push_back(static_cast<std::uint32_t>(i));
  }
}

bool DemSolver::compute_loads(bool finish_step, const std::atomic<bool>* stop, bool progressed) {
  return std::visit(
      [&](const auto& law) {
        return compute_loads_with(law, settings_.time_step, finish_step, stop, progressed);
      },
      law_);
}

template <typename Law>
bool DemSolver::compute_loads_with(const Law& law, double dt, bool finish_step,
                                   const std::atomic<bool>* stop, bool progressed) {
  const bool any_frozen = !frozen.empty();
  const double two_k_pp = 2.0 * settings_.particle_conductivity;
  const double two_k_pw = 2.0 * settings_.wall_conductivity;
  const Vec2 g = settings_.gravity;
  const bool rolling = law.has_rolling_friction();
  const auto n = static_cast<std::ptrdiff_t>(p_.size());
  std::int64_t pw_contacts = 0;

  // What a partner contributes, packed in one cache line per particle: the pair loop reads
  // one line per partner instead of eight arrays. Loads accumulate in `load_` likewise. Made
  // by step()'s drift when it can be (packed_current_).
  if (load_part_ == LoadPart::pack) {
    if (!packed_current_) {
      packed_.resize(p_.size());
      load_.resize(p_.size());
      const double m0 = n > 0 ? p_.mass[0] : 0, inertia0 = n > 0 ? p_.inertia[0] : 0;
      const double r0 = n > 0 ? p_.radius[0] : 0;
      bool one_kind = true;
#pragma omp parallel for schedule(static) if (n >= kThreadedMin) reduction(&& : one_kind)
      for (std::ptrdiff_t i = 0; i < n; ++i) {
        packed_[i] = {p_.x[0][i],  p_.x[1][i],   p_.v[0][i], p_.v[1][i],
                      p_.omega[i], p_.radius[i], p_.mass[i], p_.temperature[i]};
        load_[i] = {};
        one_kind = one_kind && p_.mass[i] == m0 && p_.inertia[i] == inertia0 && p_.radius[i] == r0;
      }
      one_pair_kind_ = one_kind;
    }
    load_part_ = LoadPart::even_bands;
    pair_contacts_ = 0;
  }
  const PackedParticle* pk = packed_.data();
  Load* load = load_.data();
  // One kind of pair (a bed of one bead): its constants once, for every contact.
  ContactInput one_kind_pair{};
  ContactDamping one_kind_eta{};
  if (one_pair_kind_ && n > 0) {
    const double m = p_.mass[0];
    const double ii = rolling ? inertia_about_surface(p_.inertia[0], m, p_.radius[0]) : 0.0;
    one_kind_pair = pair_constants(m, m, ii, ii, rolling);
    one_kind_eta = law.damping(one_kind_pair);
  }
  const bool one_kind = one_pair_kind_;

  // Particle pairs, Newton's third law applied at once (each pair computed once, its loads
  // added to both bodies). The particles are sorted by cell, so a band of kBandRows cell rows
  // is a range of particles whose partners lie in the band or in the band above (half
  // stencil). Even bands run in parallel, then odd ones: no two threads write one particle,
  // and every particle's sum comes in the same order whatever the number of threads.
  const std::size_t bands = band_start_.size() - 1;
  for (std::size_t parity = 0; parity < 2; ++parity) {
    if (load_part_ != (parity == 0 ? LoadPart::even_bands : LoadPart::odd_bands)) continue;
    std::int64_t pp_contacts = 0;
    const std::size_t half = (bands + 1 - parity) / 2;
    // The team's threads take the bands in order from a counter, each until none is left or
    // `stop` is set (after a band of its own, when the call has done nothing yet); each
    // finishes the band it took, so the bands below the counter are then all done, and a later
    // call takes the rest (next_band_).
    const std::size_t first = next_band_;
    std::atomic<std::size_t> next{first};
    // Each thread of the team takes bands until none is left (inline where the team would be
    // one thread: core/parallel.hpp).
    const auto take_bands = [&](std::int64_t& contacts) {
      for (bool done_one = progressed;; done_one = true) {
        if (done_one && stop_requested(stop)) break;
        const std::size_t hb = next.fetch_add(1, std::memory_order_relaxed);
        if (hb >= half) break;
        const std::size_t band = 2 * hb + parity;
        // The constants of the last pair (m*, I_r and the damping), kept while the pairs have the
        // same masses and inertias (in a bed of one bead size, all of them): two square roots and
        // three divisions a contact saved, the result the same to the bit.
        std::array<double, 4> cached_pair{-1.0, -1.0, -1.0, -1.0};
        ContactInput cached = one_kind_pair;
        ContactBatch batch;
        ContactDamping eta = one_kind_eta;
        // 2. and 3. for the pairs gathered so far.
        const auto run_batch = [&] {
          contacts += batch.size;
          // 2. The law for all of them at once (no dependence between contacts: vector code).
          if (one_kind) {
            contact_batch<true>(law, batch, one_kind_pair, one_kind_eta, dt, two_k_pp);
          } else {
            contact_batch<false>(law, batch, one_kind_pair, one_kind_eta, dt, two_k_pp);
          }
          // 3. Their loads on both bodies and their histories, in the loop's order: every
          // particle's sums come in the order they did contact by contact.
          for (std::uint32_t c = 0; c < batch.size; ++c) {
            const std::uint32_t k = batch.entry[c];
            nbr_tx_[k] = batch.tx[c];
            nbr_ty_[k] = batch.ty[c];
            nbr_roll_[k] = batch.roll[c];
            Load& own = load[batch.i[c]];
            own.fx += batch.fx[c];
            own.fy += batch.fy[c];
            own.torque += batch.torque_a[c];
            own.heat += batch.heat[c];
            Load& other = load[batch.j[c]];
            other.fx -= batch.fx[c];
            other.fy -= batch.fy[c];
            other.torque += batch.torque_b[c];
            other.heat -= batch.heat[c];
          }
          batch.size = 0;
        };
        // 1. The touching pairs, in the loop's order (particle, then list entry), with what the
        // law needs of them, gathered into the batch; the others forget their history.
        for (std::uint32_t i = band_start_[band]; i < band_start_[band + 1]; ++i) {
          const PackedParticle& a = pk[i];
          for (std::uint32_t k = nbr_offsets_[i]; k < nbr_offsets_[i + 1]; ++k) {
            const std::uint32_t j = nbr_partner_[k];
            const PackedParticle& b = pk[j];
            const double dx = b.x - a.x;
            const double dy = b.y - a.y;
            const double d2 = dot(Vec2{{dx, dy}}, Vec2{{dx, dy}});
            const double rsum = a.radius + b.radius;
            if (d2 >= rsum * rsum) {
              // Not touching: forget the history (written only when there is one to forget).
              if (nbr_tx_[k] != 0 || nbr_ty_[k] != 0 || nbr_roll_[k] != 0) {
                nbr_tx_[k] = nbr_ty_[k] = nbr_roll_[k] = 0;
              }
              continue;
            }
            if (batch.size == ContactBatch::kCapacity) run_batch();
            const std::uint32_t c = batch.size++;
            batch.i[c] = i;
            batch.j[c] = j;
            batch.entry[c] = k;
            batch.dx[c] = dx;
            batch.dy[c] = dy;
            batch.d2[c] = d2;
            batch.ra[c] = a.radius;
            batch.rb[c] = b.radius;
            batch.vax[c] = a.vx;
            batch.vay[c] = a.vy;
            batch.wa[c] = a.omega;
            batch.vbx[c] = b.vx;
            batch.vby[c] = b.vy;
            batch.wb[c] = b.omega;
            batch.dtemp[c] = b.temperature - a.temperature;
            batch.tx[c] = nbr_tx_[k];
            batch.ty[c] = nbr_ty_[k];
            batch.roll[c] = nbr_roll_[k];
            if (!one_kind) {
              // The bodies' inertias about the contact point, needed only for rolling resistance.
              const double ii =
                  rolling ? inertia_about_surface(p_.inertia[i], a.mass, a.radius) : 0.0;
              const double ij =
                  rolling ? inertia_about_surface(p_.inertia[j], b.mass, b.radius) : 0.0;
              const std::array<double, 4> pair{a.mass, b.mass, ii, ij};
              if (pair != cached_pair) {
                cached = pair_constants(a.mass, b.mass, ii, ij, rolling);
                eta = law.damping(cached);
                cached_pair = pair;
              }
              batch.effective_mass[c] = cached.effective_mass;
              batch.rolling_inertia[c] = cached.rolling_inertia;
              batch.eta_n[c] = eta.normal;
              batch.eta_t[c] = eta.tangential;
              batch.eta_r[c] = eta.rolling;
            }
          }
        }
        run_batch();
      }
    };
    if (n >= kThreadedMin && team_would_share()) {
#pragma omp parallel reduction(+ : pp_contacts)
      take_bands(pp_contacts);
    } else {
      take_bands(pp_contacts);
    }
    pair_contacts_ += pp_contacts;
    next_band_ = std::min(next.load(), half);
    progressed = progressed || next_band_ > first;
    if (next_band_ < half) return false;  // stopped: the rest of this part at the next call
    next_band_ = 0;
    load_part_ = parity == 0 ? LoadPart::odd_bands : LoadPart::walls;
  }
  // Walls, gravity and the external loads, per particle; then the end of the step.
  if (progressed && stop_requested(stop)) return false;
  // The walls first, for the particles with a wall feature in reach (most have none): their
  // loads added to the pair loop's, in the order the one loop over particles added them.
  const auto nw = static_cast<std::ptrdiff_t>(wall_particles_.size());
  const auto wall_loads = [&](std::ptrdiff_t w, std::int64_t& contacts) {
    const std::uint32_t i = wall_particles_[w];
    const PackedParticle& a = pk[i];
    Vec2 f{{load[i].fx, load[i].fy}};
    double torque = load[i].torque;
    double heat = load[i].heat;
    const Vec2 xi{{a.x, a.y}};
    const double ri = a.radius;
    const std::uint32_t w0 = wall_offsets_[i];
    const std::uint32_t w1 = wall_offsets_[i + 1];
    // Which wall features the particle touches now, with the contact vector.
    std::array<Vec2, kMaxWallCandidates> contact_vector;
    std::uint32_t touching_mask = 0;
    for (std::uint32_t k = w0; k < w1 && k - w0 < kMaxWallCandidates; ++k) {
      const std::uint32_t feature = wall_feature_[k];
      Vec2 c;
      if (!walls_.closest_point(feature, xi, wall_shift_[walls_.feature_wall(feature)], c)) {
        continue;
      }
      const Vec2 d = c - xi;
      const double d2 = dot(d, d);
      if (d2 < ri * ri && d2 > 0) {
        touching_mask |= 1U << (k - w0);
        contact_vector[k - w0] = d;
      }
    }
    // A particle passing from one face of a wall to the next (over a polygon's vertex) keeps its
    // tangential spring and rolling angle: a contact that starts on a feature takes the history
    // of a contact with the same wall that ends in this step.
    for (std::uint32_t k = w0; k < w1 && k - w0 < kMaxWallCandidates; ++k) {
      const bool starts = (touching_mask >> (k - w0) & 1U) && wall_tx_[k] == 0 &&
                          wall_ty_[k] == 0 && wall_roll_[k] == 0;
      if (!starts) continue;
      const std::uint32_t wall = walls_.feature_wall(wall_feature_[k]);
      for (std::uint32_t e = w0; e < w1 && e - w0 < kMaxWallCandidates; ++e) {
        const bool ends = !(touching_mask >> (e - w0) & 1U) &&
                          (wall_tx_[e] != 0 || wall_ty_[e] != 0 || wall_roll_[e] != 0);
        if (!ends || walls_.feature_wall(wall_feature_[e]) != wall) continue;
        wall_tx_[k] = wall_tx_[e];
        wall_ty_[k] = wall_ty_[e];
        wall_roll_[k] = wall_roll_[e];
        wall_tx_[e] = wall_ty_[e] = wall_roll_[e] = 0;
        break;
      }
    }
    for (std::uint32_t k = w0; k < w1; ++k) {
      const std::uint32_t feature = wall_feature_[k];
      const std::uint32_t wall = walls_.feature_wall(feature);
      Vec2 d{};
      bool touching = false;
      if (k - w0 < kMaxWallCandidates) {
        touching = touching_mask >> (k - w0) & 1U;
        d = contact_vector[k - w0];
      } else {  // beyond the small table: no history hand-over, same contact test
        Vec2 c;
        if (walls_.closest_point(feature, xi, wall_shift_[wall], c)) {
          d = c - xi;
          touching = dot(d, d) < ri * ri && dot(d, d) > 0;
        }
      }
      if (!touching) {
        wall_tx_[k] = wall_ty_[k] = wall_roll_[k] = wall_heat_[k] = 0;
        continue;
      }
      ++contacts;
      const double d2 = dot(d, d);
      const double dist = std::sqrt(d2);
      const Vec2 nrm = (1.0 / dist) * d;
      ContactInput in;
      in.normal = nrm;
      in.overlap = ri - dist;
      in.relative_velocity = Vec2{{a.vx, a.vy}} + cross(a.omega, dist * nrm) - wall_velocity_[wall];
      in.relative_omega = a.omega;
      in.effective_mass = a.mass;
      in.rolling_inertia = rolling ? inertia_about_surface(p_.inertia[i], a.mass, ri) : 0.0;
      in.time_step = dt;
      ContactHistory h{{{wall_tx_[k], wall_ty_[k]}}, wall_roll_[k]};
      const ContactOutput out = law(in, h);
      wall_tx_[k] = h.tangential_displacement[0];
      wall_ty_[k] = h.tangential_displacement[1];
      wall_roll_[k] = h.rolling_angle;
      f += out.normal_force + out.tangential_force;
      torque += cross(dist * nrm, out.tangential_force) + out.rolling_torque;
      // Eqs. 16-17: sphere against a plane, contact radius a^2 = r^2 - dist^2.
      const WallProperties& wp = walls_.walls[wall];
      double q = 0;
      if (!wp.adiabatic) q = two_k_pw * std::sqrt(ri * ri - d2) * (wp.temperature - a.temperature);
      wall_heat_[k] = q;
      heat += q;
    }

    load[i] = {f[0], f[1], torque, heat};
  };
  if (n >= kThreadedMin && team_would_share()) {
#pragma omp parallel for schedule(static) reduction(+ : pw_contacts)
    for (std::ptrdiff_t w = 0; w < nw; ++w) wall_loads(w, pw_contacts);
  } else {
    for (std::ptrdiff_t w = 0; w < nw; ++w) wall_loads(w, pw_contacts);
  }

  // Then gravity, the external loads and the end of the step, particle by particle.
  const EndOfStep arrays{p_.mass.data(),
                         p_.inertia.data(),
                         p_.heat_capacity.data(),
                         p_.external_force[0].data(),
                         p_.external_force[1].data(),
                         p_.external_heat_rate.data(),
                         any_frozen ? frozen.data() : nullptr,
                         p_.force[0].data(),
                         p_.force[1].data(),
                         p_.torque.data(),
                         p_.heat_rate.data(),
                         p_.temperature.data(),
                         p_.v[0].data(),
                         p_.v[1].data(),
                         p_.omega.data()};
  const auto finish = [&](std::ptrdiff_t begin, std::ptrdiff_t end) {
    if (!finish_step) {
      end_of_step<false, false>(begin, end, load, arrays, dt, g);
    } else if (any_frozen) {
      end_of_step<true, true>(begin, end, load, arrays, dt, g);
    } else {
      end_of_step<true, false>(begin, end, load, arrays, dt, g);
    }
  };
  if (n >= kThreadedMin && team_would_share()) {  // as the kick and drift
#pragma omp parallel
    {
      const auto [first, last] = thread_range(n);
      finish(first, last);
    }
  } else {
    finish(0, n);
  }

  // Heat from each wall, summed in particle order (deterministic).
  std::fill(wall_heat_rate_.begin(), wall_heat_rate_.end(), 0.0);
  std::fill(feature_heat_rate_.begin(), feature_heat_rate_.end(), 0.0);
  for (std::size_t k = 0; k < wall_feature_.size(); ++k) {
    if (wall_heat_[k] == 0) continue;
    const std::uint32_t feature = wall_feature_[k];
    feature_heat_rate_[feature] += wall_heat_[k];
    wall_heat_rate_[walls_.feature_wall(feature)] += wall_heat_[k];
  }
  stats_.particle_contacts = pair_contacts_;
  stats_.wall_contacts = pw_contacts;
  load_part_ = LoadPart::pack;
  packed_current_ = false;  // the caller may change the particles before the next step
  return true;
}

}  // namespace ember::dem
