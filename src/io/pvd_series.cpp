#include "io/pvd_series.hpp"

#include <fmt/format.h>

#include <charconv>
#include <fstream>
#include <optional>
#include <ostream>
#include <sstream>
#include <string_view>
#include <system_error>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace ember::io {
namespace {

std::string xml_escape(std::string_view s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string xml_unescape(std::string_view s) {
  static constexpr std::pair<std::string_view, char> entities[] = {
      {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
  std::string out;
  for (std::size_t i = 0; i < s.size();) {
    bool replaced = false;
    if (s[i] == '&') {
      for (const auto& [entity, c] : entities) {
        if (s.substr(i, entity.size()) == entity) {
          out += c;
          i += entity.size();
          replaced = true;
          break;
        }
      }
    }
    if (!replaced) out += s[i++];
  }
  return out;
}

// The value of attribute `name` in one XML tag, or nothing if the tag has none.
std::optional<std::string> attribute(std::string_view tag, std::string_view name) {
  for (std::size_t at = tag.find(name); at != std::string_view::npos; at = tag.find(name, at + 1)) {
    // A whole attribute name: preceded by white space, followed by '=' and a quote.
    if (at == 0 || (tag[at - 1] != ' ' && tag[at - 1] != '\t' && tag[at - 1] != '\n')) continue;
    std::size_t q = at + name.size();
    while (q < tag.size() && (tag[q] == ' ' || tag[q] == '=')) ++q;
    if (q >= tag.size() || (tag[q] != '"' && tag[q] != '\'')) continue;
    const std::size_t end = tag.find(tag[q], q + 1);
    if (end == std::string_view::npos) return std::nullopt;
    return xml_unescape(tag.substr(q + 1, end - q - 1));
  }
  return std::nullopt;
}

}  // namespace

PvdSeries::PvdSeries(std::filesystem::path pvd_path) : path_(std::move(pvd_path)) {}

PvdSeries PvdSeries::resume(const std::filesystem::path& pvd_path) {
  PvdSeries series(pvd_path);
  if (!std::filesystem::exists(pvd_path)) return series;
  std::ifstream in(pvd_path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  if (!in || text.find("<VTKFile") == std::string::npos ||
      text.find("type=\"Collection\"") == std::string::npos) {
    throw InputError(fmt::format("{}: not a ParaView .pvd collection", pvd_path.string()));
  }
  for (std::size_t at = text.find("<DataSet"); at != std::string::npos;
       at = text.find("<DataSet", at + 1)) {
    const std::size_t end = text.find('>', at);
    if (end == std::string::npos) {
      throw InputError(fmt::format("{}: unterminated <DataSet> tag", pvd_path.string()));
    }
    const std::string_view tag(text.data() + at, end - at);
    const auto time = attribute(tag, "timestep");
    const auto file = attribute(tag, "file");
    Entry entry;
    bool numeric = false;
    if (time) {
      const char* last = time->data() + time->size();
      const auto [stop, ec] = std::from_chars(time->data(), last, entry.time);
      numeric = ec == std::errc{} && stop == last;
    }
    if (!numeric || !file) {
      throw InputError(fmt::format("{}: <DataSet> tag without a numeric timestep and a file: {}",
                                   pvd_path.string(), tag));
    }
    entry.file = *file;
    series.entries_.push_back(std::move(entry));
  }
  return series;
}

void PvdSeries::add(double time, const std::filesystem::path& file_relative_to_pvd) {
  entries_.push_back({time, file_relative_to_pvd.generic_string()});
  write();
}

void PvdSeries::drop_after(double time) {
  const auto old_size = entries_.size();
  std::erase_if(entries_, [time](const Entry& e) { return e.time > time; });
  if (entries_.size() != old_size) write();
}

void PvdSeries::write() const {
  write_file_atomically(path_, [&](std::ostream& out) {
    out << "<?xml version=\"1.0\"?>\n"
           "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
           "  <Collection>\n";
    // {} prints the shortest text that reads back as the same double: resume() is exact.
    for (const Entry& e : entries_) {
      out << fmt::format("    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>\n",
                         e.time, xml_escape(e.file));
    }
    out << "  </Collection>\n"
           "</VTKFile>\n";
  });
}

}  // namespace ember::io
