#include "coupling/models.hpp"

#include <fmt/format.h>

#include <string>

#include "core/error.hpp"

namespace ember::coupling {
namespace {

template <typename Table>
const auto& find_model(const Table& table, std::string_view name, const char* family) {
  std::string names;
  for (const auto& row : table) {
    if (row.name == name) return row;
    names += (names.empty() ? "" : ", ") + std::string(row.name);
  }
  throw InputError(fmt::format("unknown {} model '{}'; allowed: {}", family, name, names));
}

}  // namespace

const DragModel& drag_model(std::string_view name) { return find_model(drag_models, name, "drag"); }

const NusseltModel& nusselt_model(std::string_view name) {
  return find_model(nusselt_models, name, "Nusselt");
}

}  // namespace ember::coupling
