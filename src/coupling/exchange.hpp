// Gas-particle exchange in one CFD step: the drag and buoyancy on every particle (Eqs. 24-29),
// the gas-particle convection (Eqs. 31-32), and their reactions on the gas per cell (Eqs. 30
// and 33), so that Newton's third law and the heat balance hold to round-off.
//
// Each particle sees the gas of the cells it overlaps, weighted by its share of each (the
// void fraction's CellShares, Eq. 20): u_p = sum_c w_c u_c, alpha_p = sum_c w_c alpha_c,
// T_p = sum_c w_c T_c; its reaction on the gas (Eqs. 30, 33) goes to the same cells with the same
// weights, so that drag acts where the solids are (a cell that holds a part of a particle but
// not its centre is not left without drag, which let the gas race along the walls and the tube).
// The reaction is split for the semi-implicit momentum equation: F_d = beta (u_p - v) with
// beta = |F_d| / |u_p - v|, and cell c receives explicit w_c (beta v - F_b) / V_c and implicit
// coefficient w_c beta / V_c (V = cell area x d_p), so that at the gas velocities the particle
// saw, sum_c V_c (explicit_c - implicit_c u_c) = -(F_d + F_b) exactly.
#pragma once

#include <vector>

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
  std::vector<double> heat;               // [W/m3], into the gas: -sum q_pf / V (Eq. 33 times c_f)
  // Each particle's reaction before it is shared out (reused between calls): beta v_p - F_b,
  // beta and q_pf.
  std::vector<Vec2> particle_explicit;
  std::vector<double> particle_beta, particle_heat;
};

// The laws the exchange uses (rows of the registries in models.hpp).
struct ExchangeModels {
  const DragModel* drag = &drag_models[0];
  const NusseltModel* nusselt = &nusselt_models[0];
};

// Sets every particle's external_force (drag + buoyancy) and external_heat_rate (Eq. 31), and
// fills `sources` per cell. gas_velocity, gas_temperature, void_fraction are cell fields;
// `shares` the particles' cells and weights (VoidFraction::shares(), of these particles in this
// order); depth is d_p of Eq. 20.
void exchange(const mesh::Mesh& mesh, const CellShares& shares, const ExchangeModels& models,
              const GasProperties& gas, const Vec2& gravity, double depth,
              const std::vector<Vec2>& gas_velocity, const std::vector<double>& gas_temperature,
              const std::vector<double>& void_fraction, dem::ParticleStore2& particles,
              ExchangeSources& sources);

}  // namespace ember::coupling
