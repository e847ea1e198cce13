// Gas-particle exchange in one CFD step: the drag and buoyancy on every particle (Eqs. 24-29),
// the gas-particle convection (Eqs. 31-32), and their reactions on the gas per cell (Eqs. 30
// and 33), so that Newton's third law and the heat balance hold to round-off.
//
// Each particle sees the gas of the cells it overlaps, weighted by its share of each (the
// void fraction's CellShares, Eq. 20): u_p = sum_c w_c u_c(x_p), alpha_p = sum_c w_c
// alpha_c(x_p), T_p = sum_c w_c T_c(x_p), where phi_c(x_p) is the cell value (`cell_shares`) or
// the cell value carried to the particle's centre by the cell's least-squares gradient and
// clipped to the range of the cell and the cells around its nodes (`linear`, GasSlopes). Its
// reaction on the gas (Eqs. 30, 33) goes to the same cells with the same weights, so that drag acts
// where the solids are (a cell that holds a part of a particle but not its centre is not left
// without drag, which let the gas race along the walls and the tube). The reaction is split for the
// semi-implicit momentum equation: F_d = beta (u_p - v) with beta = |F_d| / |u_p - v|; cell c
// receives the implicit coefficient w_c beta / V_c (V = cell area x d_p) on its velocity and the
// explicit w_c (beta (v - u_p + u_c^n) - F_b) / V_c, with u_c^n its velocity now, so that at
// u = u^n the gas gets exactly -(F_d + F_b) of every particle, cell by cell.
#pragma once

#include <algorithm>
#include <span>
#include <vector>

#include "cfd/gradient.hpp"
#include "coupling/models.hpp"
#include "coupling/void_fraction.hpp"
#include "dem/particle_store.hpp"
#include "mesh/mesh.hpp"

namespace ember::coupling {

struct GasProperties {
  double density = 1.225;        // rho_f [kg/m3]
  double viscosity = 1.72e-5;    // mu [Pa s]
  double conductivity = 0.0242;  // k_f [W/m/K]
  double heat_capacity = 1006;   // c_f [J/kg/K]
};

struct ExchangeSources {
  std::vector<Vec2> momentum_explicit;    // [N/m3]
  std::vector<double> momentum_implicit;  // [kg/m3/s], multiplies u_cell with a minus sign
  // Eq. 33, into the gas at T^n [W/m3]: each particle gives each of its cells its share of
  // h A (T_p - T_f), with T_f that cell's own gas temperature at the particle, so a cell colder
  // than its particles is heated by them and one hotter cooled, never the other way round (the
  // sum over a particle's cells is -q_pf). heat_conductance = sum w h A / V [W/m3/K], the cells'
  // exchange conductance: the smoothing spreads it with the heat, and it bounds the explicit
  // step (CoupledSolver::heat_exchange_number()).
  std::vector<double> heat;
  std::vector<double> heat_conductance;
  // Each particle's reaction before it is shared out (reused between calls): beta (v_p - u_p)
  // - F_b, beta and h A; and per share (as CellShares::cells) the gas temperature of that cell
  // at the particle, which the heat of the share is exchanged with.
  std::vector<Vec2> particle_explicit;
  std::vector<double> particle_beta, particle_conductance;
  std::vector<double> share_gas_temperature;
};

// A cell field carried linearly to a point of a cell: phi_c + grad_c . (x - x_c), clipped to
// [low_c, high_c], the range of the cell and the cells that share a node with it (no new
// extrema).
struct LinearCellField {
  std::vector<Vec3> gradient;
  std::vector<double> low, high;
  std::vector<double> node_low, node_high;  // work space of fit()

  // Fits the gradients (least squares over the face neighbours) and ranges of `phi`.
  void fit(const mesh::Mesh& mesh, const cfd::LeastSquaresGradient& gradients,
           std::span<const double> phi);
  [[nodiscard]] double at(const mesh::Mesh& mesh, std::span<const double> phi, std::size_t c,
                          const Vec2& x) const {
    const Vec3& xc = mesh.cell_centres[c];
    const double v = phi[c] + gradient[c][0] * (x[0] - xc[0]) + gradient[c][1] * (x[1] - xc[1]);
    return std::clamp(v, low[c], high[c]);
  }
};

// The gas fields with their slopes, for the `linear` view of the gas from a particle.
struct GasSlopes {
  std::vector<double> ux, uy;  // the gas velocity's components
  LinearCellField slope_ux, slope_uy, slope_alpha, slope_temperature;

  // Fits the slopes of the fields exchange() is given.
  void fit(const mesh::Mesh& mesh, const cfd::LeastSquaresGradient& gradients,
           const std::vector<Vec2>& gas_velocity, std::span<const double> void_fraction,
           std::span<const double> gas_temperature);
};

// The laws the exchange uses (rows of the registries in models.hpp).
struct ExchangeModels {
  const DragModel* drag = &drag_models[0];
  const NusseltModel* nusselt = &nusselt_models[0];
};

// What the exchange reads besides the particles (the arguments of exchange() below).
struct ExchangeInputs {
  const mesh::Mesh* mesh = nullptr;
  const CellShares* shares = nullptr;
  ExchangeModels models;
  GasProperties gas;
  Vec2 gravity{};
  double depth = 0;
  const std::vector<Vec2>* gas_velocity = nullptr;
  const std::vector<double>* gas_temperature = nullptr;
  const std::vector<double>* void_fraction = nullptr;
  const std::vector<Vec2>* cell_velocity = nullptr;
  const GasSlopes* slopes = nullptr;
};

// exchange() in three parts, for a caller that shares the particles out between threads
// itself: exchange_begin (checks, sizes and zeroes), exchange_particles for ranges of particles
// (disjoint ranges at once on any threads: each particle's loads depend on it alone), then
// exchange_share_out (the reactions into the cells, in particle order). The same results as
// exchange(), however the ranges fall.
void exchange_begin(const ExchangeInputs& in, const dem::ParticleStore2& particles,
                    ExchangeSources& sources);
void exchange_particles(const ExchangeInputs& in, std::size_t begin, std::size_t end,
                        dem::ParticleStore2& particles, ExchangeSources& sources);
// (On two threads, from 2,048 particles on, its momentum and heat parts side by side.)
void exchange_share_out(const ExchangeInputs& in, const dem::ParticleStore2& particles,
                        ExchangeSources& sources);
// exchange_particles for all the particles, in ranges over the threads of a parallel region
// (from 2,048 particles on).
void exchange_all_particles(const ExchangeInputs& in, dem::ParticleStore2& particles,
                            ExchangeSources& sources);

// Sets every particle's external_force (drag + buoyancy) and external_heat_rate (Eq. 31), and
// fills `sources` per cell. gas_velocity (the one particles see), gas_temperature,
// void_fraction and cell_velocity (u^n, the momentum equation's unknown now) are cell fields;
// `shares` the particles' cells and weights (VoidFraction::shares(), of these particles in this
// order); depth is d_p of Eq. 20; `slopes` (GasSlopes of the same fields) for the linear view,
// nullptr for the cell values.
void exchange(const mesh::Mesh& mesh, const CellShares& shares, const ExchangeModels& models,
              const GasProperties& gas, const Vec2& gravity, double depth,
              const std::vector<Vec2>& gas_velocity, const std::vector<double>& gas_temperature,
              const std::vector<double>& void_fraction, const std::vector<Vec2>& cell_velocity,
              dem::ParticleStore2& particles, ExchangeSources& sources,
              const GasSlopes* slopes = nullptr);

}  // namespace ember::coupling
