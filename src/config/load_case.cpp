// Reads a case file against the schema (case_schema.cpp), checks the rules that join several keys
// (validate) and writes the resolved case back as YAML.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "config/case_config.hpp"
#include "config/schema.hpp"
#include "core/error.hpp"

namespace ember::config {
namespace {

namespace fs = std::filesystem;

std::string parent_of(const std::string& path) {
  const auto dot = path.rfind('.');
  return dot == std::string::npos ? "" : path.substr(0, dot);
}

std::string name_of(const std::string& path) {
  const auto dot = path.rfind('.');
  return dot == std::string::npos ? path : path.substr(dot + 1);
}

std::string join_path(const std::string& parent, const std::string& name) {
  return parent.empty() ? name : parent + "." + name;
}

// The rows directly below `parent` ("" for the top level, "walls[]" for a wall), in table order.
std::vector<const KeySpec*> children(const std::string& parent) {
  std::vector<const KeySpec*> out;
  for (const auto& key : case_schema()) {
    if (parent_of(key.path) == parent) out.push_back(&key);
  }
  return out;
}

// The gas boundary keys that belong to some types only: validate() refuses them with the other
// types, and resolved_yaml leaves them out there (their defaults are filled in for every type).
struct GasBoundaryKey {
  std::string_view key;
  std::vector<std::string_view> types;
};
const std::vector<GasBoundaryKey> gas_boundary_keys{
    {"velocity", {"velocity_inlet"}},
    {"intensity", {"velocity_inlet"}},
    {"length_scale", {"velocity_inlet"}},
    {"pressure", {"pressure_outlet"}},
    {"temperature", {"velocity_inlet", "wall"}},
};

bool gas_boundary_key_applies(std::string_view key, std::string_view type) {
  for (const GasBoundaryKey& k : gas_boundary_keys) {
    if (k.key == key) return std::find(k.types.begin(), k.types.end(), type) != k.types.end();
  }
  return true;  // patch, type: keys of every boundary
}

int line_of(const YAML::Node& node) { return node.Mark().line + 1; }

// A node as the user wrote it, for "got '...'" (flow style for lists and maps).
std::string node_text(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  YAML::Emitter out;
  out.SetSeqFormat(YAML::Flow);
  out.SetMapFormat(YAML::Flow);
  out << node;
  return out.c_str();
}

// "got 'abc'", saying when the value is empty or was quoted (a quoted scalar is a string).
std::string got(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "got an empty value";
  if (node.IsScalar() && node.Tag() == "!") {
    return fmt::format("got '{}' (quoted, so a string)", node.Scalar());
  }
  return fmt::format("got '{}'", node_text(node));
}

// Plain scalars only: quoting a value or tagging it says it is not a number.
bool is_plain_scalar(const YAML::Node& node) { return node.IsScalar() && node.Tag() == "?"; }

std::string strip_plus(const std::string& text) {
  if (text.size() > 1 && text[0] == '+') return text.substr(1);
  return text;
}

std::optional<double> parse_number(const YAML::Node& node) {
  if (!is_plain_scalar(node)) return std::nullopt;
  const std::string text = strip_plus(node.Scalar());
  double value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc{} || end != text.data() + text.size() || !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

std::optional<std::int64_t> parse_integer(const YAML::Node& node) {
  if (!is_plain_scalar(node)) return std::nullopt;
  const std::string text = strip_plus(node.Scalar());
  std::int64_t value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc{} || end != text.data() + text.size()) return std::nullopt;
  return value;
}

bool in_range(double v, const Range& range) {
  if (range.min && (range.min->inclusive ? v < range.min->value : v <= range.min->value)) {
    return false;
  }
  if (range.max && (range.max->inclusive ? v > range.max->value : v >= range.max->value)) {
    return false;
  }
  return true;
}

// Gmsh parameter names are .geo identifiers.
bool is_identifier(const std::string& name) {
  if (name.empty() || std::isdigit(static_cast<unsigned char>(name[0]))) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
}

// Where each key given in the file was written: "walls[1].patch" -> line.
using Lines = std::map<std::string, int>;

class Reader {
 public:
  Reader(std::string file, fs::path folder, CaseConfig& config)
      : file_(std::move(file)), folder_(std::move(folder)), config_(config) {}

  void read(const YAML::Node& root) {
    lines_[""] = line_of(root);
    read_map(&root, "", "", line_of(root), 0);
  }

  const Lines& lines() const { return lines_; }

 private:
  [[noreturn]] void fail(int line, const std::string& path, const std::string& problem) const {
    if (path.empty()) throw InputError(fmt::format("{}:{}: {}", file_, line, problem));
    throw InputError(fmt::format("{}:{}: {}: {}", file_, line, path, problem));
  }

  // `node` null: a defaulted map that the file leaves out, read as empty.
  void read_map(const YAML::Node* node, const std::string& schema_path, const std::string& shown,
                int line, std::size_t item) {
    const auto keys = children(schema_path);
    std::map<std::string, std::pair<YAML::Node, YAML::Node>> given;
    if (node != nullptr) {
      for (auto it = node->begin(); it != node->end(); ++it) {
        const std::string name = node_text(it->first);
        const int key_line = line_of(it->first);
        if (const auto seen = given.find(name); seen != given.end()) {
          fail(key_line, join_path(shown, name),
               fmt::format("key given twice (first at line {})", line_of(seen->second.first)));
        }
        const bool known = std::any_of(keys.begin(), keys.end(),
                                       [&](const KeySpec* k) { return name_of(k->path) == name; });
        if (!known) fail(key_line, shown, unknown_key(name, keys));
        given.emplace(name, std::pair{it->first, it->second});
      }
    }
    for (const KeySpec* key : keys) {
      const std::string name = name_of(key->path);
      const std::string key_shown = join_path(shown, name);
      if (const auto it = given.find(name); it != given.end()) {
        read_key(*key, it->second.first, it->second.second, key_shown, item);
        continue;
      }
      switch (key->presence) {
        case Presence::required:
          fail(line, shown, fmt::format("missing required key '{}' ({})", name, key->description));
        case Presence::defaulted:
          if (key->type == KeyType::map) {
            key->bind.set(config_, item, Value{true});
            read_map(nullptr, key->path, key_shown, line, item);
          } else {
            key->bind.set(config_, item, key->default_value);
          }
          break;
        case Presence::derived:
          key->bind.set(config_, item, key->derive(config_, item));
          break;
        case Presence::optional:
          break;
      }
    }
  }

  std::string unknown_key(const std::string& name, const std::vector<const KeySpec*>& keys) const {
    // Suggest the nearest name only when it is close in absolute and in relative terms, so that
    // a short unrelated word ("foo") gets the list instead of a random 3-letter key.
    const KeySpec* nearest = nullptr;
    std::size_t best = 0;
    std::vector<std::string> names;
    for (const KeySpec* k : keys) {
      const std::string candidate = name_of(k->path);
      names.push_back(candidate);
      const std::size_t d = levenshtein(name, candidate);
      if (d <= 3 && 2 * d < std::max(name.size(), candidate.size()) &&
          (nearest == nullptr || d < best)) {
        nearest = k;
        best = d;
      }
    }
    if (nearest != nullptr) {
      return fmt::format("unknown key '{}'; did you mean '{}'?", name, name_of(nearest->path));
    }
    return fmt::format("unknown key '{}'; allowed keys: {}", name, fmt::join(names, ", "));
  }

  void read_key(const KeySpec& key, const YAML::Node& key_node, const YAML::Node& value,
                const std::string& shown, std::size_t item) {
    const int line = line_of(key_node);
    lines_[shown] = line;
    switch (key.type) {
      case KeyType::map:
        if (!value.IsMap()) fail(line, shown, "expected a map, " + got(value));
        key.bind.set(config_, item, Value{true});
        read_map(&value, key.path, shown, line, item);
        return;
      case KeyType::list:
        read_list(key, value, shown, line);
        return;
      case KeyType::number_map:
        key.bind.set(config_, item, read_number_map(value, shown, line));
        return;
      default:
        key.bind.set(config_, item, read_scalar(key, value, shown, line));
        return;
    }
  }

  void read_list(const KeySpec& key, const YAML::Node& value, const std::string& shown, int line) {
    if (!value.IsSequence()) fail(line, shown, "expected a list, " + got(value));
    if (value.size() < key.min_items) {
      fail(line, shown,
           fmt::format(
               "expected at least {} item{}, got {}", key.min_items, key.min_items > 1 ? "s" : "",
               value.size() == 0 ? std::string("an empty list") : fmt::format("{}", value.size())));
    }
    key.bind.set(config_, 0, Value{static_cast<std::int64_t>(value.size())});
    for (std::size_t i = 0; i < value.size(); ++i) {
      const YAML::Node element = value[i];
      const std::string element_shown = fmt::format("{}[{}]", shown, i);
      const int element_line = element.Mark().line >= 0 ? line_of(element) : line;
      if (!element.IsMap()) fail(element_line, element_shown, "expected a map, " + got(element));
      lines_[element_shown] = element_line;
      read_map(&element, key.path + "[]", element_shown, element_line, i);
    }
  }

  Value read_number_map(const YAML::Node& value, const std::string& shown, int line) {
    if (!value.IsMap()) fail(line, shown, "expected a map, " + got(value));
    std::map<std::string, double> numbers;
    for (auto it = value.begin(); it != value.end(); ++it) {
      const std::string name = node_text(it->first);
      const std::string entry = join_path(shown, name);
      const int entry_line = line_of(it->first);
      if (!is_identifier(name)) {
        fail(entry_line, shown,
             fmt::format("'{}' is not a valid parameter name (letters, digits and _, not starting "
                         "with a digit)",
                         name));
      }
      if (numbers.count(name) != 0) fail(entry_line, entry, "key given twice");
      const auto number = parse_number(it->second);
      if (!number) fail(entry_line, entry, "expected a number, " + got(it->second));
      numbers[name] = *number;
    }
    return numbers;
  }

  Value read_scalar(const KeySpec& key, const YAML::Node& value, const std::string& shown,
                    int line) {
    if (value.IsScalar() && value.Tag() != "?" && value.Tag() != "!") {
      std::string tag = value.Tag();
      if (const std::string core = "tag:yaml.org,2002:"; tag.rfind(core, 0) == 0) {
        tag = "!!" + tag.substr(core.size());
      }
      fail(line, shown, fmt::format("YAML tag '{}' is not supported; write the plain value", tag));
    }
    switch (key.type) {
      case KeyType::number: {
        const auto number = parse_number(value);
        if (!number) fail(line, shown, "expected a number, " + got(value));
        check_range(key, *number, value, shown, line);
        return *number;
      }
      case KeyType::integer: {
        const auto integer = parse_integer(value);
        if (!integer) fail(line, shown, "expected an integer, " + got(value));
        check_range(key, static_cast<double>(*integer), value, shown, line);
        return *integer;
      }
      case KeyType::boolean:
        if (is_plain_scalar(value) && (value.Scalar() == "true" || value.Scalar() == "false")) {
          return value.Scalar() == "true";
        }
        fail(line, shown, "expected true or false, " + got(value));
      case KeyType::string:
        if (!value.IsScalar()) fail(line, shown, "expected a string, " + got(value));
        return value.Scalar();
      case KeyType::enumeration:
        if (!value.IsScalar()) fail(line, shown, "expected a string, " + got(value));
        if (std::find(key.choices.begin(), key.choices.end(), value.Scalar()) ==
            key.choices.end()) {
          fail(line, shown,
               fmt::format("unknown value '{}'; allowed: {}", value.Scalar(),
                           fmt::join(key.choices, ", ")));
        }
        return value.Scalar();
      case KeyType::vec2: {
        const auto fail_vec2 = [&] {
          fail(line, shown, "expected a list of 2 numbers, " + got(value));
        };
        if (!value.IsSequence() || value.size() != 2) fail_vec2();
        Vec2 v{};
        for (std::size_t k = 0; k < 2; ++k) {
          const auto number = parse_number(value[k]);
          if (!number) fail_vec2();
          v[static_cast<int>(k)] = *number;
        }
        return v;
      }
      case KeyType::path:
        return read_path(key, value, shown, line);
      default:
        break;
    }
    throw std::logic_error("schema: key '" + key.path + "' has no scalar type");
  }

  void check_range(const KeySpec& key, double number, const YAML::Node& value,
                   const std::string& shown, int line) const {
    if (!in_range(number, key.range)) {
      fail(line, shown,
           fmt::format("value {} is out of range; allowed: {}", value.Scalar(),
                       range_text(key.range)));
    }
  }

  fs::path read_path(const KeySpec& key, const YAML::Node& value, const std::string& shown,
                     int line) const {
    if (!value.IsScalar() || value.Scalar().empty()) {
      fail(line, shown, "expected a file path, " + got(value));
    }
    const fs::path given = value.Scalar();
    if (!key.choices.empty() && std::find(key.choices.begin(), key.choices.end(),
                                          given.extension().string()) == key.choices.end()) {
      fail(line, shown,
           fmt::format("unsupported file type '{}'; allowed extensions: {}", given.string(),
                       fmt::join(key.choices, ", ")));
    }
    // Relative to the case file's folder, so a case runs the same from any working folder.
    fs::path absolute = (folder_ / given).lexically_normal();
    if (key.must_exist) {
      std::error_code ec;
      if (!fs::exists(absolute, ec)) {
        fail(line, shown, fmt::format("file '{}' does not exist", absolute.string()));
      }
      if (fs::is_directory(absolute, ec)) {
        fail(line, shown, fmt::format("'{}' is a folder, not a file", absolute.string()));
      }
    }
    return absolute;
  }

  std::string file_;
  fs::path folder_;
  CaseConfig& config_;
  Lines lines_;
};

// The rules that join several keys, after every key has been read on its own.
void validate(const CaseConfig& c, const Lines& lines, const std::string& file) {
  const auto line = [&](const std::string& path) {
    const auto it = lines.find(path);
    return it == lines.end() ? 1 : it->second;
  };
  const auto fail = [&](const std::string& path, const std::string& problem) {
    throw InputError(fmt::format("{}:{}: {}: {}", file, line(path), path, problem));
  };

  if (c.dimension == 3) fail("dimension", "3D is not built yet; allowed: 2");

  for (std::size_t i = 0; i < c.walls.size(); ++i) {
    const WallConfig& wall = c.walls[i];
    const std::string shown = fmt::format("walls[{}]", i);
    const bool has_temperature = lines.count(shown + ".temperature") != 0;
    if (wall.adiabatic && has_temperature) {
      fail(shown + ".temperature",
           "not allowed with thermal: adiabatic; remove it or set thermal: fixed");
    }
    if (!wall.adiabatic && !has_temperature) {
      fail(shown, fmt::format("missing required key 'temperature' ({}), needed with thermal: fixed",
                              schema_key("walls[].temperature").description));
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (c.walls[j].patch == wall.patch) {
        fail(shown + ".patch",
             fmt::format("patch '{}' is listed twice (also in walls[{}])", wall.patch, j));
      }
    }
  }

  if (c.fill.has_value() == !c.restart.read.empty()) {
    throw InputError(fmt::format(
        "{}: give exactly one of 'fill' (build a new bed) and 'restart.read' (start from a packed "
        "bed)",
        file));
  }

  if (c.fill) {
    const FillConfig& f = *c.fill;
    if (!(f.region_min[0] < f.region_max[0] && f.region_min[1] < f.region_max[1])) {
      fail("fill.region",
           fmt::format("min must be less than max in each component; got min [{}, {}], max "
                       "[{}, {}]",
                       f.region_min[0], f.region_min[1], f.region_max[0], f.region_max[1]));
    }
  }

  if (c.gas) {
    for (std::size_t i = 0; i < c.gas->boundaries.size(); ++i) {
      const GasBoundaryConfig& b = c.gas->boundaries[i];
      const std::string shown = fmt::format("gas.boundaries[{}]", i);
      for (std::size_t j = 0; j < i; ++j) {
        if (c.gas->boundaries[j].patch == b.patch) {
          fail(shown + ".patch", fmt::format("patch '{}' is listed twice (also in "
                                             "gas.boundaries[{}])",
                                             b.patch, j));
        }
      }
      for (const GasBoundaryKey& key : gas_boundary_keys) {
        if (!gas_boundary_key_applies(key.key, b.type) &&
            lines.count(shown + "." + std::string(key.key)) != 0) {
          fail(shown + "." + std::string(key.key),
               fmt::format("not allowed with type: {}; it is a key of {}", b.type,
                           fmt::join(key.types, " and ")));
        }
      }
    }
  }
  if (c.tube && !c.gas) {
    fail("tube",
         "needs a gas block: the heat transfer coefficients are taken against the "
         "gas temperature of the bed");
  }
  if (!c.gas && lines.count("coupling") != 0) {
    fail("coupling", "has no effect without a gas block; remove it or add gas");
  }

  // A cell smaller than the neighbour-list reach would miss pairs; the relative slack accepts a
  // value typed as the decimal sum.
  const double reach = c.particles.diameter + c.dem.skin;
  if (c.dem.cell_size < reach * (1 - 1e-12)) {
    fail("dem.cell_size", fmt::format("value {} is smaller than particles.diameter + dem.skin = {}",
                                      c.dem.cell_size, reach));
  }
}

std::string read_text(const fs::path& file) {
  const auto fail = [&](const std::string& why) {
    throw InputError(fmt::format("{}: cannot read case file: {}", file.string(), why));
  };
  std::error_code ec;
  if (!fs::exists(file, ec)) fail("no such file");
  if (fs::is_directory(file, ec)) fail("it is a folder");
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void emit_map(YAML::Emitter& out, const CaseConfig& c, const std::string& parent,
              std::size_t item) {
  for (const KeySpec* key : children(parent)) {
    if (key->given && !key->given(c, item)) continue;
    if (parent == "gas.boundaries[]" && c.gas &&
        !gas_boundary_key_applies(name_of(key->path), c.gas->boundaries[item].type)) {
      continue;
    }
    const Value v = key->bind.get(c, item);
    out << YAML::Key << name_of(key->path) << YAML::Value;
    switch (key->type) {
      case KeyType::map:
        out << YAML::BeginMap;
        emit_map(out, c, key->path, item);
        out << YAML::EndMap;
        break;
      case KeyType::list: {
        out << YAML::BeginSeq;
        const auto n = static_cast<std::size_t>(std::get<std::int64_t>(v));
        for (std::size_t i = 0; i < n; ++i) {
          out << YAML::BeginMap;
          emit_map(out, c, key->path + "[]", i);
          out << YAML::EndMap;
        }
        out << YAML::EndSeq;
        break;
      }
      case KeyType::number_map:
        out << YAML::Flow << YAML::BeginMap;
        for (const auto& [name, number] : std::get<std::map<std::string, double>>(v)) {
          out << YAML::Key << name << YAML::Value << fmt::format("{}", number);
        }
        out << YAML::EndMap;
        break;
      case KeyType::vec2: {
        const Vec2 x = std::get<Vec2>(v);
        out << YAML::Flow << YAML::BeginSeq << fmt::format("{}", x[0]) << fmt::format("{}", x[1])
            << YAML::EndSeq;
        break;
      }
      case KeyType::number:
        out << fmt::format("{}", std::get<double>(v));
        break;
      case KeyType::integer:
        out << fmt::format("{}", std::get<std::int64_t>(v));
        break;
      case KeyType::boolean:
        out << (std::get<bool>(v) ? "true" : "false");
        break;
      case KeyType::enumeration:
        out << std::get<std::string>(v);
        break;
      case KeyType::string:
      case KeyType::path:
        out << YAML::DoubleQuoted
            << (std::holds_alternative<std::string>(v) ? std::get<std::string>(v)
                                                       : std::get<fs::path>(v).string());
        break;
    }
  }
}

}  // namespace

CaseConfig load_case(const fs::path& file) {
  const std::string shown = file.string();
  const std::string text = read_text(file);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    if (e.mark.is_null()) throw InputError(fmt::format("{}: YAML syntax error: {}", shown, e.msg));
    throw InputError(fmt::format("{}:{}: YAML syntax error: {}", shown, e.mark.line + 1, e.msg));
  }
  if (!root.IsDefined() || root.IsNull()) {
    throw InputError(fmt::format("{}: case file is empty", shown));
  }
  if (!root.IsMap()) {
    throw InputError(fmt::format("{}:{}: expected a map of keys at the top level, {}", shown,
                                 line_of(root), got(root)));
  }

  CaseConfig config;
  config.file = fs::absolute(file).lexically_normal();
  Reader reader(shown, config.file.parent_path(), config);
  reader.read(root);
  validate(config, reader.lines(), shown);
  return config;
}

std::string resolved_yaml(const CaseConfig& config) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  emit_map(out, config, "", 0);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

namespace {

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// "  key: value" -> "  key" (indentation kept: it is the nesting); "" for any other line (list
// items, block headers without a value).
std::string scalar_key(const std::string& line) {
  const auto colon = line.find(": ");
  const auto first = line.find_first_not_of(' ');
  if (colon == std::string::npos || first == std::string::npos || line[first] == '-') return "";
  return line.substr(0, colon);
}

std::size_t indent_of(const std::string& line) {
  const auto first = line.find_first_not_of(' ');
  return first == std::string::npos ? line.size() : first;
}

// Whether `key` is a key of lines[from...] before its block ends (a line indented less).
bool in_rest_of_block(const std::vector<std::string>& lines, std::size_t from,
                      const std::string& key) {
  const std::size_t indent = indent_of(key);
  for (std::size_t k = from; k < lines.size() && indent_of(lines[k]) >= indent; ++k) {
    if (scalar_key(lines[k]) == key) return true;
  }
  return false;
}

}  // namespace

ResolvedCaseComparison compare_resolved(const std::string& written, const std::string& now) {
  const std::vector<std::string> a = lines_of(written);
  const std::vector<std::string> b = lines_of(now);
  ResolvedCaseComparison result;
  std::size_t i = 0, j = 0;
  while (i < a.size() || j < b.size()) {
    if (i < a.size() && j < b.size() && a[i] == b[j]) {
      ++i, ++j;
      continue;
    }
    // A key the writer did not have: a scalar line of `now` whose key the rest of the block in
    // `written` does not hold (the same key with another value is a change, not an addition).
    const std::string key = j < b.size() ? scalar_key(b[j]) : "";
    if (!key.empty() && !in_rest_of_block(a, i, key)) {
      result.added.push_back(b[j++]);
      continue;
    }
    result.mismatch = fmt::format("line {} of the resolved case: checkpoint '{}', case '{}'", i + 1,
                                  i < a.size() ? a[i] : "(end)", j < b.size() ? b[j] : "(end)");
    break;
  }
  return result;
}

}  // namespace ember::config
