#include "dem/particle_store.hpp"

namespace ember::dem {
namespace {

template <typename T>
void permute_array(std::vector<T>& a, const std::vector<std::uint32_t>& order,
                   std::vector<T>& tmp) {
  tmp.resize(a.size());
  for (std::size_t i = 0; i < order.size(); ++i) tmp[i] = a[order[i]];
  a.swap(tmp);
}

// Applies f to every per-particle array of the store, in one place, so that a new member cannot
// be forgotten by reserve, add or permute.
template <int Dim, typename F>
void for_each_array(ParticleStore<Dim>& s, F&& f) {
  for (int k = 0; k < Dim; ++k) {
    f(s.x[k]);
    f(s.v[k]);
    f(s.force[k]);
    f(s.external_force[k]);
  }
  f(s.omega);
  f(s.torque);
  f(s.heat_rate);
  f(s.external_heat_rate);
  f(s.radius);
  f(s.mass);
  f(s.inertia);
  f(s.heat_capacity);
  f(s.temperature);
}

}  // namespace

template <int Dim>
void ParticleStore<Dim>::reserve(std::size_t n) {
  for_each_array(*this, [n](auto& a) { a.reserve(n); });
  id.reserve(n);
  cell_hint.reserve(n);
}

template <int Dim>
void ParticleStore<Dim>::add(std::int64_t particle_id, const Vec<Dim>& position,
                             double particle_radius, double particle_mass, double particle_inertia,
                             double particle_heat_capacity, double particle_temperature) {
  for_each_array(*this, [](auto& a) { a.push_back(0.0); });
  const std::size_t i = size() - 1;
  for (int k = 0; k < Dim; ++k) x[k][i] = position[k];
  radius[i] = particle_radius;
  mass[i] = particle_mass;
  inertia[i] = particle_inertia;
  heat_capacity[i] = particle_heat_capacity;
  temperature[i] = particle_temperature;
  id.push_back(particle_id);
  cell_hint.push_back(-1);
}

template <int Dim>
void ParticleStore<Dim>::permute(const std::vector<std::uint32_t>& order) {
  std::vector<double> tmp;
  for_each_array(*this, [&](auto& a) { permute_array(a, order, tmp); });
  std::vector<std::int64_t> tmp_id;
  permute_array(id, order, tmp_id);
  if (cell_hint.size() == order.size()) {
    std::vector<std::int32_t> tmp_hint;
    permute_array(cell_hint, order, tmp_hint);
  } else {
    cell_hint.assign(order.size(), -1);
  }
}

template struct ParticleStore<2>;

}  // namespace ember::dem
