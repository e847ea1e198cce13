// Gas-particle exchange in one CFD step: the drag and buoyancy on every particle (Eqs. 24-29),
// the gas-particle convection (Eqs. 31-32), and their reactions on the gas per cell (Eqs. 30
// and 33), so that Newton's third law and the heat balance hold to round-off.
//
// Each particle takes the gas state of the cell that holds its centre (the paper's "particles
// in the CFD cell" of Eq. 30) and the void fraction there. The reaction on the gas is split for
// the semi-implicit momentum equation: the drag is F_d = beta (u - v) with
// beta = |F_d| / |u - v| per particle, so the cell source -sum(F_d + F_b) / V becomes
// S = explicit - implicit_coefficient * u_cell with explicit = sum(beta v - F_b) / V and
// implicit_coefficient = sum(beta) / V (V = cell area x d_p, Eq. 20). The particle sees exactly
// beta (u_cell - v): the gas's source at the same u_cell is exactly minus it.
#pragma once

#include <vector>

#include "coupling/cell_locator.hpp"
#include "coupling/models.hpp"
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
};

// The laws the exchange uses (rows of the registries in models.hpp).
struct ExchangeModels {
  const DragModel* drag = &drag_models[0];
  const NusseltModel* nusselt = &nusselt_models[0];
};

// Sets every particle's external_force (drag + buoyancy) and external_heat_rate (Eq. 31), and
// fills `sources` per cell. gas_velocity, gas_temperature, void_fraction are cell fields;
// depth is d_p of Eq. 20.
void exchange(const mesh::Mesh& mesh, const CellLocator& locator, const ExchangeModels& models,
              const GasProperties& gas, const Vec2& gravity, double depth,
              const std::vector<Vec2>& gas_velocity, const std::vector<double>& gas_temperature,
              const std::vector<double>& void_fraction, dem::ParticleStore2& particles,
              ExchangeSources& sources);

}  // namespace ember::coupling
