#include "dem/contact/contact_model.hpp"

#include <fmt/format.h>

#include "core/error.hpp"

namespace ember::dem {

ContactModel make_contact_model(std::string_view name, const ContactParameters& p) {
  std::string names;
  for (const auto& entry : contact_models) {
    if (entry.name == name) return entry.make(p);
    names += names.empty() ? "" : ", ";
    names += entry.name;
  }
  throw InputError(fmt::format("unknown contact model '{}'; allowed: {}", name, names));
}

}  // namespace ember::dem
