#include "coupling/exchange.hpp"

#include <omp.h>

#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "coupling/nusselt/ranz_marshall.hpp"

namespace ember::coupling {

void LinearCellField::fit(const mesh::Mesh& mesh, const cfd::LeastSquaresGradient& gradients,
                          std::span<const double> phi) {
  const auto nc = static_cast<std::size_t>(mesh.n_cells());
  const int ni = mesh.n_internal_faces();
  // Boundary faces (used only where a cell has too few neighbours) take the cell's value.
  std::vector<double> boundary(static_cast<std::size_t>(mesh.n_boundary_faces()));
  for (int f = ni; f < mesh.n_faces(); ++f) {
    boundary[static_cast<std::size_t>(f - ni)] = phi[static_cast<std::size_t>(mesh.owner[f])];
  }
  gradient.resize(nc);
  gradients.compute(phi, boundary, gradient);
  // The range over the cells that share a node with the cell (Kuzmin's vertex-based limiter
  // stencil): a linear field inside the cell stays within it, as every vertex lies among the
  // centres of the cells around it.
  const auto np = static_cast<std::size_t>(mesh.n_points());
  node_low.assign(np, INFINITY);
  node_high.assign(np, -INFINITY);
  for (std::size_t c = 0; c < nc; ++c) {
    for (int v : mesh.nodes_of_cell(static_cast<int>(c))) {
      const auto n = static_cast<std::size_t>(v);
      node_low[n] = std::min(node_low[n], phi[c]);
      node_high[n] = std::max(node_high[n], phi[c]);
    }
  }
  low.resize(nc);
  high.resize(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    low[c] = high[c] = phi[c];
    for (int v : mesh.nodes_of_cell(static_cast<int>(c))) {
      low[c] = std::min(low[c], node_low[static_cast<std::size_t>(v)]);
      high[c] = std::max(high[c], node_high[static_cast<std::size_t>(v)]);
    }
  }
}

void GasSlopes::fit(const mesh::Mesh& mesh, const cfd::LeastSquaresGradient& gradients,
                    const std::vector<Vec2>& gas_velocity, std::span<const double> void_fraction,
                    std::span<const double> gas_temperature) {
  ux.resize(gas_velocity.size());
  uy.resize(gas_velocity.size());
  for (std::size_t c = 0; c < gas_velocity.size(); ++c) {
    ux[c] = gas_velocity[c][0];
    uy[c] = gas_velocity[c][1];
  }
  slope_ux.fit(mesh, gradients, ux);
  slope_uy.fit(mesh, gradients, uy);
  slope_alpha.fit(mesh, gradients, void_fraction);
  slope_temperature.fit(mesh, gradients, gas_temperature);
}

void exchange_begin(const ExchangeInputs& in, const dem::ParticleStore2& p,
                    ExchangeSources& sources) {
  if (in.shares->offsets.size() != p.size() + 1) {
    throw Error(
        "exchange: the cell shares are not of these particles (compute the void fraction "
        "first)");
  }
  const auto n_cells = static_cast<std::size_t>(in.mesh->n_cells());
  sources.momentum_explicit.assign(n_cells, {});
  sources.momentum_implicit.assign(n_cells, 0.0);
  sources.heat.assign(n_cells, 0.0);
  sources.heat_conductance.assign(n_cells, 0.0);
  sources.particle_explicit.resize(p.size());
  sources.particle_beta.resize(p.size());
  sources.share_gas_temperature.resize(in.shares->cells.size());
  sources.particle_conductance.resize(p.size());
}

void exchange_particles(const ExchangeInputs& in, std::size_t begin, std::size_t end,
                        dem::ParticleStore2& p, ExchangeSources& sources) {
  const mesh::Mesh& mesh = *in.mesh;
  const CellShares& shares = *in.shares;
  const GasProperties& gas = in.gas;
  const GasSlopes* slopes = in.slopes;
  const std::vector<Vec2>& gas_velocity = *in.gas_velocity;
  const std::vector<double>& gas_temperature = *in.gas_temperature;
  const std::vector<double>& void_fraction = *in.void_fraction;
  const double prandtl = gas.viscosity * gas.heat_capacity / gas.conductivity;
  for (std::size_t i = begin; i < end; ++i) {
    const std::uint32_t first = shares.offsets[i], last = shares.offsets[i + 1];
    if (first == last) {  // outside the gas: no exchange
      p.external_force[0][i] = p.external_force[1][i] = p.external_heat_rate[i] = 0;
      sources.particle_explicit[i] = {};
      sources.particle_beta[i] = sources.particle_conductance[i] = 0;
      continue;
    }
    // The gas at the particle: its cells weighted by its share of each.
    Vec2 u{};
    double alpha = 0, t_gas = 0;
    if (slopes) {
      const Vec2 x = p.position(i);
      for (std::uint32_t k = first; k < last; ++k) {
        const auto c = static_cast<std::size_t>(shares.cells[k]);
        const double w = shares.weights[k];
        u += w * Vec2{{slopes->slope_ux.at(mesh, slopes->ux, c, x),
                       slopes->slope_uy.at(mesh, slopes->uy, c, x)}};
        alpha += w * slopes->slope_alpha.at(mesh, void_fraction, c, x);
        const double t_at = slopes->slope_temperature.at(mesh, gas_temperature, c, x);
        sources.share_gas_temperature[k] = t_at;
        t_gas += w * t_at;
      }
    } else {
      for (std::uint32_t k = first; k < last; ++k) {
        const auto c = static_cast<std::size_t>(shares.cells[k]);
        const double w = shares.weights[k];
        u += w * gas_velocity[c];
        alpha += w * void_fraction[c];
        t_gas += w * gas_temperature[c];
        sources.share_gas_temperature[k] = gas_temperature[c];
      }
    }
    const double d = 2 * p.radius[i];
    const Vec2 slip = u - p.velocity(i);
    const double speed = norm(slip);
    const Vec2 drag = in.models.drag->force(slip, alpha, d, gas.density, gas.viscosity);
    const double beta = speed > 0 ? norm(drag) / speed : 0.0;
    // Eq. 29: buoyancy, against gravity.
    const Vec2 buoyancy = (-std::numbers::pi / 6 * d * d * d * gas.density) * in.gravity;
    p.external_force[0][i] = drag[0] + buoyancy[0];
    p.external_force[1][i] = drag[1] + buoyancy[1];
    const double re = gas.density * d * alpha * speed / gas.viscosity;  // Eq. 28
    const double conductance =
        RanzMarshall::conductance(in.models.nusselt->nusselt(re, prandtl), d, gas.conductivity);
    const double q = conductance * (t_gas - p.temperature[i]);  // Eq. 31
    p.external_heat_rate[i] = q;
    sources.particle_explicit[i] = beta * (p.velocity(i) - u) - buoyancy;
    sources.particle_beta[i] = beta;
    sources.particle_conductance[i] = conductance;
  }
}

namespace {

// The share-out's momentum part, its heat part, or both: each cell field is summed in particle
// order either way, so the parts may run on two threads at once with the same bits.
template <bool Momentum, bool Heat>
void share_out(const ExchangeInputs& in, const dem::ParticleStore2& p, ExchangeSources& sources) {
  const mesh::Mesh& mesh = *in.mesh;
  const CellShares& shares = *in.shares;
  const std::vector<Vec2>& cell_velocity = *in.cell_velocity;
  const double depth = in.depth;
  // Eqs. 30, 33: the reactions, per unit cell volume V = area x d_p (Eq. 20), shared out.
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::uint32_t k = shares.offsets[i]; k < shares.offsets[i + 1]; ++k) {
      const auto c = static_cast<std::size_t>(shares.cells[k]);
      const double w = shares.weights[k] / (mesh.cell_volumes[c] * depth);
      if constexpr (Momentum) {
        sources.momentum_explicit[c] +=
            w * (sources.particle_explicit[i] + sources.particle_beta[i] * cell_velocity[c]);
        sources.momentum_implicit[c] += w * sources.particle_beta[i];
      }
      if constexpr (Heat) {
        // The gas of cell c at the particle: the cell's value, or its linear view there.
        const double g = w * sources.particle_conductance[i];
        sources.heat[c] -= g * (sources.share_gas_temperature[k] - p.temperature[i]);
        sources.heat_conductance[c] += g;
      }
    }
  }
}

}  // namespace

void exchange_share_out(const ExchangeInputs& in, const dem::ParticleStore2& p,
                        ExchangeSources& sources) {
  if (p.size() < 2048 || omp_get_max_threads() < 2) {
    share_out<true, true>(in, p, sources);
    return;
  }
#pragma omp parallel sections num_threads(2)
  {
#pragma omp section
    share_out<true, false>(in, p, sources);
#pragma omp section
    share_out<false, true>(in, p, sources);
  }
}

void exchange(const mesh::Mesh& mesh, const CellShares& shares, const ExchangeModels& models,
              const GasProperties& gas, const Vec2& gravity, double depth,
              const std::vector<Vec2>& gas_velocity, const std::vector<double>& gas_temperature,
              const std::vector<double>& void_fraction, const std::vector<Vec2>& cell_velocity,
              dem::ParticleStore2& p, ExchangeSources& sources, const GasSlopes* slopes) {
  const ExchangeInputs in{&mesh,          &shares,        models,        gas,
                          gravity,        depth,          &gas_velocity, &gas_temperature,
                          &void_fraction, &cell_velocity, slopes};
  exchange_begin(in, p, sources);
  // Each particle's loads in parallel; the reactions are then shared out to the cells in
  // particle order, so the sums are the same on any number of threads.
  exchange_all_particles(in, p, sources);
  exchange_share_out(in, p, sources);
}

void exchange_all_particles(const ExchangeInputs& in, dem::ParticleStore2& p,
                            ExchangeSources& sources) {
  const std::size_t n = p.size();
#pragma omp parallel if (n >= 2048)
  {
    const auto [first, last] = thread_range(n);
    exchange_particles(in, first, last, p, sources);
  }
}

}  // namespace ember::coupling
