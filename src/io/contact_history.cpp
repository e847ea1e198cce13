#include "io/contact_history.hpp"

#include <fmt/format.h>

#include "core/error.hpp"

namespace ember::io {

RestartExtras resume_extras(const dem::DemSolver& solver) {
  const dem::DemSolver::ContactHistories h = solver.contact_histories();
  const auto& p = solver.particles();
  RestartExtras e;
  e.integer["contacts/pair_first"] = h.pair_first;
  e.integer["contacts/pair_second"] = h.pair_second;
  e.real["contacts/pair_tangential_x"] = h.pair_tx;
  e.real["contacts/pair_tangential_y"] = h.pair_ty;
  e.real["contacts/pair_rolling_angle"] = h.pair_roll;
  e.integer["contacts/wall_particle"] = h.wall_particle;
  e.integer["contacts/wall_feature"] = h.wall_feature;
  e.real["contacts/wall_tangential_x"] = h.wall_tx;
  e.real["contacts/wall_tangential_y"] = h.wall_ty;
  e.real["contacts/wall_rolling_angle"] = h.wall_roll;
  e.real["loads/force_x"] = p.force[0];
  e.real["loads/force_y"] = p.force[1];
  e.real["loads/torque"] = p.torque;
  e.real["loads/heat_rate"] = p.heat_rate;
  return e;
}

std::optional<dem::DemSolver::ContactHistories> resume_state_from(const RestartExtras& e,
                                                                  dem::ParticleStore2& particles,
                                                                  const std::string& file) {
  if (!e.integer.contains("contacts/pair_first")) return std::nullopt;
  auto integer = [&](const char* name) { return e.integer_values(name, file); };
  auto real = [&](const char* name, std::size_t length) {
    return e.real_values(name, file, "", static_cast<std::ptrdiff_t>(length));
  };
  dem::DemSolver::ContactHistories h;
  h.pair_first = integer("contacts/pair_first");
  h.pair_second = integer("contacts/pair_second");
  h.wall_particle = integer("contacts/wall_particle");
  h.wall_feature = integer("contacts/wall_feature");
  const std::size_t np = h.pair_first.size(), nw = h.wall_particle.size();
  if (h.pair_second.size() != np || h.wall_feature.size() != nw) {
    throw InputError(fmt::format("{}: the /contacts datasets differ in length", file));
  }
  h.pair_tx = real("contacts/pair_tangential_x", np);
  h.pair_ty = real("contacts/pair_tangential_y", np);
  h.pair_roll = real("contacts/pair_rolling_angle", np);
  h.wall_tx = real("contacts/wall_tangential_x", nw);
  h.wall_ty = real("contacts/wall_tangential_y", nw);
  h.wall_roll = real("contacts/wall_rolling_angle", nw);
  const std::size_t n = particles.size();
  particles.force[0] = real("loads/force_x", n);
  particles.force[1] = real("loads/force_y", n);
  particles.torque = real("loads/torque", n);
  particles.heat_rate = real("loads/heat_rate", n);
  return h;
}

}  // namespace ember::io
