// The coupling's model families, each an explicit registry table (STYLE.md): a case file picks
// a law by name, an unknown name fails with the list of valid ones. One row per law; the law
// itself is a header of pure functions.
#pragma once

#include <array>
#include <string_view>

#include "coupling/drag/di_felice.hpp"
#include "coupling/nusselt/ranz_marshall.hpp"

namespace ember::coupling {

// Drag laws: force on a particle from the slip u - v, the void fraction around it, its diameter
// and the gas density and viscosity.
using DragForce = Vec2 (*)(const Vec2& slip, double alpha, double diameter, double gas_density,
                           double gas_viscosity);
struct DragModel {
  std::string_view name;
  DragForce force;
};
inline constexpr std::array<DragModel, 1> drag_models{{
    {"di_felice", &DiFelice::force},
}};

// Nusselt correlations: Nu from the particle Reynolds number (Eq. 28) and the Prandtl number.
using NusseltNumber = double (*)(double re, double prandtl);
struct NusseltModel {
  std::string_view name;
  NusseltNumber nusselt;
};
inline constexpr std::array<NusseltModel, 1> nusselt_models{{
    {"ranz_marshall", &RanzMarshall::nusselt},
}};

// The row called `name`; ember::InputError listing the valid names otherwise.
const DragModel& drag_model(std::string_view name);
const NusseltModel& nusselt_model(std::string_view name);

}  // namespace ember::coupling
