// The declared schema of a case file: one table row per key, read by the loader (load_case), the
// resolved-case writer (resolved_yaml) and the documentation (schema_markdown, docs/case-file.md).
// Adding a key is one row in case_schema.cpp plus one member in case_config.hpp.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "config/case_config.hpp"
#include "core/vec.hpp"

namespace ember::config {

enum class KeyType {
  number,       // a plain (unquoted) decimal number
  integer,      // a plain decimal integer: 1.5 and 1e3 are refused
  string,       // any scalar, quoted or not
  boolean,      // plain true or false only (not yes/no/on/off)
  vec2,         // a list of 2 numbers
  enumeration,  // one of KeySpec::choices
  path,         // a file path, relative to the case file's folder; made absolute
  map,          // a map whose keys are the rows below it
  list,         // a list of maps whose keys are the rows below "<path>[]"
  number_map,   // a map of free names to numbers
};

enum class Presence {
  required,   // must be given
  defaulted,  // KeySpec::default_value when absent; an absent map is read as an empty map
  derived,    // KeySpec::derive(case) when absent, from keys read before it
  optional,   // nothing is stored when absent
};

struct Bound {
  double value = 0;
  bool inclusive = false;
};

// Allowed interval of a number or integer; an unset side is unbounded.
struct Range {
  std::optional<Bound> min, max;
};

inline Range greater_than(double v) { return {Bound{v, false}, std::nullopt}; }
inline Range at_least(double v) { return {Bound{v, true}, std::nullopt}; }
inline Range interval(Bound lo, Bound hi) { return {lo, hi}; }

// A key's value once read from YAML (or its default). monostate: "not given".
using Value = std::variant<std::monostate, bool, std::int64_t, double, std::string, Vec2,
                           std::filesystem::path, std::map<std::string, double>>;

// Where a key's value lives in CaseConfig. `item` is the index in the enclosing list of maps (one
// level of lists only), 0 elsewhere.
struct Binding {
  std::function<void(CaseConfig&, std::size_t item, const Value&)> set;
  std::function<Value(const CaseConfig&, std::size_t item)> get;
};

struct KeySpec {
  std::string path;  // "particles.diameter"; keys of list items: "walls[].patch"
  KeyType type = KeyType::number;
  Presence presence = Presence::required;
  std::string description;  // one line, with the unit in brackets
  Range range{};
  std::vector<std::string> choices{};  // enumeration: the values; path: allowed extensions
  Value default_value{};               // Presence::defaulted
  std::string default_text{};          // how the docs show the default (derived, optional)
  std::function<Value(const CaseConfig&, std::size_t item)> derive{};  // Presence::derived
  Binding bind{};             // none for maps that only group keys
  std::size_t min_items = 0;  // list: fewest items
  bool must_exist = false;    // path: the file must exist
  // Optional keys and maps: whether the case holds a value, so resolved_yaml can leave it out.
  std::function<bool(const CaseConfig&, std::size_t item)> given{};
};

// Every key of the case file, parents before their children, in the order the docs list them.
const std::vector<KeySpec>& case_schema();

// The row of `path` ("particles.diameter", "walls[].patch"); throws std::out_of_range.
const KeySpec& schema_key(const std::string& path);

// The schema as a Markdown table: key, type, default, allowed values, description.
std::string schema_markdown();

// "> 0", ">= 0", "(0, 1]"; empty when unbounded.
std::string range_text(const Range& range);

// Edit distance between two key names, for "did you mean" hints.
std::size_t levenshtein(const std::string& a, const std::string& b);

// Binding helpers: the table says where each key goes with member pointers, not hand-written
// lambdas. A section may be a std::optional (fill), which the setter creates on first use.
namespace bind_detail {

template <class T>
void assign(T& out, const Value& v) {
  if constexpr (std::is_same_v<T, bool>) {
    out = std::get<bool>(v);
  } else if constexpr (std::is_integral_v<T>) {
    out = static_cast<T>(std::get<std::int64_t>(v));  // the schema range keeps it in bounds
  } else if constexpr (std::is_same_v<T, std::filesystem::path>) {
    if (const auto* s = std::get_if<std::string>(&v)) {
      out = *s;
    } else {
      out = std::get<std::filesystem::path>(v);
    }
  } else {
    out = std::get<T>(v);
  }
}

template <class T>
Value to_value(const T& x) {
  // Integers (but not bool) are held as int64; everything else as it is.
  if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
    return static_cast<std::int64_t>(x);
  } else {
    return x;
  }
}

template <class S>
auto& section(S& s) {
  return s;
}
template <class S>
auto& section(std::optional<S>& s) {
  if (!s) s.emplace();
  return *s;
}
template <class S>
const auto& section(const std::optional<S>& s) {
  return s.value();
}

}  // namespace bind_detail

// A top-level member: `name`.
template <class T>
Binding member(T CaseConfig::*m) {
  return {[m](CaseConfig& c, std::size_t, const Value& v) { bind_detail::assign(c.*m, v); },
          [m](const CaseConfig& c, std::size_t) { return bind_detail::to_value(c.*m); }};
}

// A member of a section: `particles.diameter` -> member(&CaseConfig::particles,
// &ParticleConfig::diameter).
template <class S, class U, class T>
Binding member(S CaseConfig::*s, T U::*m) {
  return {[s, m](CaseConfig& c, std::size_t, const Value& v) {
            bind_detail::assign(bind_detail::section(c.*s).*m, v);
          },
          [s, m](const CaseConfig& c, std::size_t) {
            return bind_detail::to_value(bind_detail::section(c.*s).*m);
          }};
}

// A member of each item of a list of maps: `walls[].patch`.
template <class U, class T>
Binding item_member(std::vector<U> CaseConfig::*list, T U::*m) {
  return {[list, m](CaseConfig& c, std::size_t i, const Value& v) {
            bind_detail::assign((c.*list).at(i).*m, v);
          },
          [list, m](const CaseConfig& c, std::size_t i) {
            return bind_detail::to_value((c.*list).at(i).*m);
          }};
}

// The list itself: sized by the loader from the number of items.
template <class U>
Binding list_size(std::vector<U> CaseConfig::*list) {
  return {[list](CaseConfig& c, std::size_t, const Value& v) {
            (c.*list).resize(static_cast<std::size_t>(std::get<std::int64_t>(v)));
          },
          [list](const CaseConfig& c, std::size_t) {
            return Value{static_cast<std::int64_t>((c.*list).size())};
          }};
}

// A member of each item of a list inside a section: `gas.boundaries[].patch` ->
// item_member(&CaseConfig::gas, &GasConfig::boundaries, &GasBoundaryConfig::patch).
template <class S, class L, class U, class T>
Binding item_member(S CaseConfig::*s, std::vector<U> L::*list, T U::*m) {
  return {[s, list, m](CaseConfig& c, std::size_t i, const Value& v) {
            bind_detail::assign((bind_detail::section(c.*s).*list).at(i).*m, v);
          },
          [s, list, m](const CaseConfig& c, std::size_t i) {
            return bind_detail::to_value((bind_detail::section(c.*s).*list).at(i).*m);
          }};
}

// A list inside a section, sized by the loader.
template <class S, class L, class U>
Binding list_size(S CaseConfig::*s, std::vector<U> L::*list) {
  return {[s, list](CaseConfig& c, std::size_t, const Value& v) {
            (bind_detail::section(c.*s).*list)
                .resize(static_cast<std::size_t>(std::get<std::int64_t>(v)));
          },
          [s, list](const CaseConfig& c, std::size_t) {
            return Value{static_cast<std::int64_t>((bind_detail::section(c.*s).*list).size())};
          }};
}

}  // namespace ember::config
