// Schema look-up and the Markdown rendering of the schema table.
#include "config/schema.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numeric>
#include <string>
#include <vector>

namespace ember::config {
namespace {

std::string type_text(const KeySpec& key) {
  switch (key.type) {
    case KeyType::number:
      return "number";
    case KeyType::integer:
      return "integer";
    case KeyType::string:
      return "string";
    case KeyType::boolean:
      return "true/false";
    case KeyType::vec2:
      return "[x, y]";
    case KeyType::enumeration:
      return "choice";
    case KeyType::path:
      return "file path";
    case KeyType::map:
      return "map";
    case KeyType::list:
      return "list of maps";
    case KeyType::number_map:
      return "map of numbers";
  }
  return "";
}

std::string value_text(const Value& value) {
  struct Visitor {
    std::string operator()(std::monostate) const { return ""; }
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int64_t i) const { return fmt::format("{}", i); }
    std::string operator()(double d) const { return fmt::format("{}", d); }
    std::string operator()(const std::string& s) const { return s; }
    std::string operator()(const Vec2& v) const { return fmt::format("[{}, {}]", v[0], v[1]); }
    std::string operator()(const std::filesystem::path& p) const { return p.string(); }
    std::string operator()(const std::map<std::string, double>& m) const {
      if (m.empty()) return "{}";
      std::string out = "{";
      for (const auto& [name, v] : m)
        out += fmt::format("{}{}: {}", out.size() > 1 ? ", " : "", name, v);
      return out + "}";
    }
  };
  return std::visit(Visitor{}, value);
}

std::string code(const std::string& text) { return "`" + text + "`"; }

std::string default_cell(const KeySpec& key) {
  switch (key.presence) {
    case Presence::required:
      return "**required**";
    case Presence::defaulted:
      if (key.type == KeyType::map) return "optional";
      if (!key.default_text.empty()) {
        return fmt::format("{} = {}", key.default_text, code(value_text(key.default_value)));
      }
      return code(value_text(key.default_value));
    case Presence::derived:
      return code(key.default_text);
    case Presence::optional:
      return key.default_text.empty() ? "optional" : key.default_text;
  }
  return "";
}

std::string allowed_cell(const KeySpec& key) {
  std::vector<std::string> parts;
  if (const std::string r = range_text(key.range); !r.empty()) parts.push_back(code(r));
  if (!key.choices.empty()) {
    std::vector<std::string> quoted;
    for (const auto& c : key.choices) quoted.push_back(code(c));
    parts.push_back(fmt::format("{}", fmt::join(quoted, ", ")));
  }
  if (key.must_exist) parts.push_back("must exist");
  if (key.min_items > 0) {
    parts.push_back(fmt::format("at least {} item{}", key.min_items, key.min_items > 1 ? "s" : ""));
  }
  return fmt::format("{}", fmt::join(parts, "; "));
}

// Markdown cells cannot hold a bare '|'.
std::string cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

const KeySpec& schema_key(const std::string& path) {
  const auto& schema = case_schema();
  const auto it =
      std::find_if(schema.begin(), schema.end(), [&](const KeySpec& k) { return k.path == path; });
  if (it == schema.end()) throw std::out_of_range("no schema key '" + path + "'");
  return *it;
}

std::string range_text(const Range& range) {
  const auto& [lo, hi] = range;
  if (lo && hi) {
    return fmt::format("{}{}, {}{}", lo->inclusive ? '[' : '(', lo->value, hi->value,
                       hi->inclusive ? ']' : ')');
  }
  if (lo) return fmt::format("{} {}", lo->inclusive ? ">=" : ">", lo->value);
  if (hi) return fmt::format("{} {}", hi->inclusive ? "<=" : "<", hi->value);
  return "";
}

std::size_t levenshtein(const std::string& a, const std::string& b) {
  // One row of the dynamic-programming table at a time.
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), std::size_t{0});
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string schema_markdown() {
  std::string out =
      "| Key | Type | Default | Allowed | Description |\n"
      "|-----|------|---------|---------|-------------|\n";
  for (const auto& key : case_schema()) {
    out += fmt::format("| {} | {} | {} | {} | {} |\n", code(key.path), type_text(key),
                       cell(default_cell(key)), cell(allowed_cell(key)), cell(key.description));
  }
  return out;
}

}  // namespace ember::config
