#include "mesh/gmsh_report.hpp"

#include <fmt/format.h>

#include <cstring>
#include <type_traits>

namespace ember::mesh {

namespace {

static_assert(sizeof(std::size_t) == sizeof(std::uint64_t));

constexpr std::uint32_t report_magic = 0x454d4252;  // "EMBR"
enum class ReportKind : std::uint32_t { model = 1, error = 2 };

// The fewest bytes a block and a curve take: the counts of a report must fit in what is left.
constexpr std::size_t smallest_block = 4 + 8 + 4 + 8 + 8 + 8;
constexpr std::size_t smallest_curve = 4 + 8 + 8;

class ReportWriter {
 public:
  template <class T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes_.append(reinterpret_cast<const char*>(&value), sizeof value);
  }
  void put_string(std::string_view s) {
    put<std::uint64_t>(s.size());
    bytes_.append(s);
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put<std::uint64_t>(v.size());
    bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void put_block(const GmshElementBlock& b) {
    put(b.type);
    put_string(b.name);
    put(b.order);
    put(b.count);
    put(b.nodes_per_element);
    put_vector(b.nodes);
  }
  [[nodiscard]] std::string take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

class ReportReader {
 public:
  explicit ReportReader(std::string_view bytes) : rest_(bytes) {}

  template <class T>
  T get(const char* what) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (rest_.size() < sizeof(T)) throw MalformedGmshReport(fmt::format("it ends before {}", what));
    T value;
    std::memcpy(&value, rest_.data(), sizeof value);
    rest_.remove_prefix(sizeof value);
    return value;
  }
  // A count of items of at least `item_size` bytes each, which must fit in what is left.
  std::uint64_t get_count(const char* what, std::size_t item_size) {
    const auto n = get<std::uint64_t>(what);
    if (n > rest_.size() / item_size) {
      throw MalformedGmshReport(fmt::format("{} count {}, more than it holds", what, n));
    }
    return n;
  }
  std::string get_string(const char* what) {
    const std::uint64_t n = get_count(what, 1);
    std::string s(rest_.substr(0, n));
    rest_.remove_prefix(n);
    return s;
  }
  template <class T>
  std::vector<T> get_vector(const char* what) {
    const std::uint64_t n = get_count(what, sizeof(T));
    std::vector<T> v(n);
    if (n > 0) std::memcpy(v.data(), rest_.data(), n * sizeof(T));
    rest_.remove_prefix(n * sizeof(T));
    return v;
  }
  GmshElementBlock get_block() {
    GmshElementBlock b;
    b.type = get<int>("an element type");
    b.name = get_string("an element type's name");
    b.order = get<int>("an element order");
    b.count = get<std::uint64_t>("an element count");
    b.nodes_per_element = get<std::uint64_t>("a node count per element");
    b.nodes = get_vector<std::size_t>("element nodes");
    // The types ember reads have their node counts; read_model indexes by them.
    const std::uint64_t expected = b.type == gmsh_line2         ? 2
                                   : b.type == gmsh_triangle3   ? 3
                                   : b.type == gmsh_quadrangle4 ? 4
                                                                : b.nodes_per_element;
    const bool fits = b.nodes_per_element == 0 ? b.nodes.empty()
                                               : b.count == b.nodes.size() / b.nodes_per_element &&
                                                     b.nodes.size() % b.nodes_per_element == 0;
    if (b.nodes_per_element != expected || !fits) {
      throw MalformedGmshReport(
          fmt::format("a block of {} elements of type {} ({} nodes each) has "
                      "{} node tags",
                      b.count, b.type, b.nodes_per_element, b.nodes.size()));
    }
    return b;
  }
  [[nodiscard]] bool at_end() const { return rest_.empty(); }

 private:
  std::string_view rest_;
};

}  // namespace

std::string encode_gmsh_model(const GmshModel& m) {
  ReportWriter w;
  w.put(report_magic);
  w.put(ReportKind::model);
  w.put_vector(m.node_tags);
  w.put_vector(m.coords);
  w.put<std::uint8_t>(m.has_3d_elements ? 1 : 0);
  w.put<std::uint64_t>(m.surface_blocks.size());
  for (const GmshElementBlock& b : m.surface_blocks) w.put_block(b);
  w.put<std::uint64_t>(m.curves.size());
  for (const GmshPhysicalCurve& c : m.curves) {
    w.put(c.tag);
    w.put_string(c.name);
    w.put<std::uint64_t>(c.blocks.size());
    for (const GmshElementBlock& b : c.blocks) w.put_block(b);
  }
  w.put(report_magic);
  return w.take();
}

std::string encode_gmsh_error(std::string_view message) {
  ReportWriter w;
  w.put(report_magic);
  w.put(ReportKind::error);
  w.put_string(message);
  w.put(report_magic);
  return w.take();
}

GmshReport decode_gmsh_report(std::string_view bytes) {
  if (bytes.empty()) throw MalformedGmshReport("it is empty");
  ReportReader r(bytes);
  if (r.get<std::uint32_t>("its header") != report_magic) {
    throw MalformedGmshReport("it does not start with the header");
  }
  GmshReport report;
  const auto kind = r.get<std::uint32_t>("its kind");
  if (kind == static_cast<std::uint32_t>(ReportKind::error)) {
    report.error = r.get_string("the message");
    if (report.error.empty()) throw MalformedGmshReport("its error message is empty");
  } else if (kind == static_cast<std::uint32_t>(ReportKind::model)) {
    GmshModel& m = report.model;
    m.node_tags = r.get_vector<std::size_t>("node tags");
    m.coords = r.get_vector<double>("node coordinates");
    if (m.coords.size() != 3 * m.node_tags.size()) {
      throw MalformedGmshReport(fmt::format("{} node tags come with {} coordinates",
                                            m.node_tags.size(), m.coords.size()));
    }
    m.has_3d_elements = r.get<std::uint8_t>("the 3D flag") != 0;
    const std::uint64_t n_blocks = r.get_count("the 2D element blocks", smallest_block);
    for (std::uint64_t i = 0; i < n_blocks; ++i) m.surface_blocks.push_back(r.get_block());
    const std::uint64_t n_curves = r.get_count("the physical curves", smallest_curve);
    for (std::uint64_t i = 0; i < n_curves; ++i) {
      GmshPhysicalCurve c;
      c.tag = r.get<int>("a physical tag");
      c.name = r.get_string("a physical name");
      const std::uint64_t n = r.get_count("a curve's element blocks", smallest_block);
      for (std::uint64_t k = 0; k < n; ++k) c.blocks.push_back(r.get_block());
      m.curves.push_back(std::move(c));
    }
  } else {
    throw MalformedGmshReport(fmt::format("it has the unknown kind {}", kind));
  }
  if (r.get<std::uint32_t>("its end mark") != report_magic) {
    throw MalformedGmshReport("its end mark is wrong");
  }
  if (!r.at_end()) throw MalformedGmshReport("bytes follow its end mark");
  return report;
}

}  // namespace ember::mesh
