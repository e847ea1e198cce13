// The contact-law family: every law is one header with a pure per-contact function and one row
// in the registry below; the loop over contacts is written once, in the DEM driver, and is
// compiled for each law through std::visit (no virtual call per contact).
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <variant>

#include "dem/contact/linear_spring_dashpot.hpp"

namespace ember::dem {

// The parameters a case may give to a contact law (each law reads the ones it uses).
using ContactParameters = LinearSpringDashpotParameters;

using ContactModel = std::variant<LinearSpringDashpot>;

struct ContactModelEntry {
  std::string_view name;
  ContactModel (*make)(const ContactParameters&);
};

template <typename Law>
ContactModel make_contact_law(const ContactParameters& p) {
  return Law(p);
}

// The registry: the case file's contact.model picks a row by name.
inline constexpr std::array<ContactModelEntry, 1> contact_models{{
    {"linear_spring_dashpot", &make_contact_law<LinearSpringDashpot>},
}};

// Throws ember::InputError naming the valid models if `name` is not registered.
ContactModel make_contact_model(std::string_view name, const ContactParameters& p);

}  // namespace ember::dem
