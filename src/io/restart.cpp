#include "io/restart.hpp"

#include <fmt/format.h>

#include <array>
#include <string_view>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/hdf5_file.hpp"

namespace ember::io {
namespace {

constexpr const char* format_name = "ember-restart";
constexpr std::int64_t dimension = 2;

// The per-particle real datasets, in file order; real_array(p, k) is the store's array for
// real_names[k]. One table for writing and reading, so that neither can miss an array.
constexpr std::array<const char*, 10> real_names{
    "x", "y", "vx", "vy", "omega", "radius", "mass", "inertia", "heat_capacity", "temperature"};

template <typename Store>  // const or not
auto& real_array(Store& p, std::size_t k) {
  switch (k) {
    case 0:
      return p.x[0];
    case 1:
      return p.x[1];
    case 2:
      return p.v[0];
    case 3:
      return p.v[1];
    case 4:
      return p.omega;
    case 5:
      return p.radius;
    case 6:
      return p.mass;
    case 7:
      return p.inertia;
    case 8:
      return p.heat_capacity;
    default:
      return p.temperature;
  }
}

std::string particle_dataset(std::string_view name) { return fmt::format("/particles/{}", name); }

void check_extra_name(const std::filesystem::path& path, const std::string& name) {
  const std::string_view top = std::string_view(name).substr(0, name.find('/'));
  const bool bad_component = name.empty() || name.front() == '/' || name.back() == '/' ||
                             name.find("//") != std::string::npos;
  if (bad_component || top == "particles" || top == "run" || name.find('/') == std::string::npos) {
    throw Error(fmt::format(
        "{}: restart extra '{}' must be 'group/name' outside the particles and run groups",
        path.string(), name));
  }
}

// Every dataset below `group` (recursively), by path without the leading '/'.
void collect_extras(const Hdf5File& file, const std::string& group, RestartExtras& extras) {
  for (const Hdf5File::Child& child : file.children(group)) {
    const std::string path = group == "/" ? "/" + child.name : group + "/" + child.name;
    if (child.kind == Hdf5File::Kind::group) {
      if (path != "/particles" && path != "/run") collect_extras(file, path, extras);
    } else if (child.kind == Hdf5File::Kind::dataset && group != "/") {
      if (file.is_integer_array(path)) {
        extras.integer[path.substr(1)] = file.read_integer_array(path);
      } else {
        extras.real[path.substr(1)] = file.read_real_array(path);
      }
    }
  }
}

RestartData read_checked(const Hdf5File& file) {
  const std::string name = file.path().string();
  const auto require_attribute = [&](const std::string& object, const char* attribute) {
    if (!file.has_attribute(object, attribute)) {
      throw InputError(
          fmt::format("{}: restart file has no attribute '{}' on '{}'", name, attribute, object));
    }
  };

  if (!file.has_attribute("/", "format")) {
    throw InputError(
        fmt::format("{}: not an ember restart file (no 'format' attribute at the root)", name));
  }
  const std::string format = file.read_string_attribute("/", "format");
  if (format != format_name) {
    throw InputError(
        fmt::format("{}: not an ember restart file (its 'format' attribute is '{}', expected '{}')",
                    name, format, format_name));
  }
  require_attribute("/", "format_version");
  const std::int64_t version = file.read_integer_attribute("/", "format_version");
  if (version != restart_format_version) {
    throw InputError(
        fmt::format("{}: restart format_version {} is not supported (this ember reads "
                    "format_version {})",
                    name, version, restart_format_version));
  }
  require_attribute("/", "dimension");
  const std::int64_t file_dimension = file.read_integer_attribute("/", "dimension");
  if (file_dimension != dimension) {
    throw InputError(
        fmt::format("{}: restart file is for dimension {}, this ember reads "
                    "dimension {}",
                    name, file_dimension, dimension));
  }

  RestartData data;
  for (const char* attribute : {"time", "step", "case_name", "case_text"}) {
    require_attribute("/run", attribute);
  }
  data.info.time = file.read_real_attribute("/run", "time");
  data.info.step = file.read_integer_attribute("/run", "step");
  data.info.case_name = file.read_string_attribute("/run", "case_name");
  data.info.case_text = file.read_string_attribute("/run", "case_text");

  // Every dataset present and of one length before anything is read.
  std::vector<std::string> names{"id"};
  names.insert(names.end(), real_names.begin(), real_names.end());
  for (const std::string& n : names) {
    if (!file.exists(particle_dataset(n))) {
      throw InputError(
          fmt::format("{}: restart file has no dataset '{}'", name, particle_dataset(n)));
    }
  }
  const std::size_t count = file.array_length(particle_dataset("id"));
  for (const std::string& n : names) {
    const std::size_t length = file.array_length(particle_dataset(n));
    if (length != count) {
      throw InputError(
          fmt::format("{}: restart datasets differ in length: '{}' has {} entries, '{}' has {}",
                      name, particle_dataset("id"), count, particle_dataset(n), length));
    }
  }

  // Built through add() so that every array of the store gets its entry, loads at zero.
  const std::vector<std::int64_t> id = file.read_integer_array(particle_dataset("id"));
  dem::ParticleStore<2> read;
  for (std::size_t k = 0; k < real_names.size(); ++k) {
    real_array(read, k) = file.read_real_array(particle_dataset(real_names[k]));
  }
  dem::ParticleStore<2>& p = data.particles;
  p.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    p.add(id[i], read.position(i), read.radius[i], read.mass[i], read.inertia[i],
          read.heat_capacity[i], read.temperature[i]);
    p.v[0][i] = read.v[0][i];
    p.v[1][i] = read.v[1][i];
    p.omega[i] = read.omega[i];
  }

  collect_extras(file, "/", data.extras);
  return data;
}

// The file's bytes, made in memory (Hdf5File::create_in_memory says why).
std::vector<char> restart_image(const std::filesystem::path& path,
                                const dem::ParticleStore<2>& particles, const RestartInfo& info,
                                const RestartExtras& extras) {
  Hdf5File file = Hdf5File::create_in_memory(path);
  file.set_string_attribute("/", "format", format_name);
  file.set_integer_attribute("/", "format_version", restart_format_version);
  file.set_integer_attribute("/", "dimension", dimension);

  file.write_array(particle_dataset("id"), particles.id);
  for (std::size_t k = 0; k < real_names.size(); ++k) {
    file.write_array(particle_dataset(real_names[k]),
                     std::span<const double>(real_array(particles, k)));
  }

  file.set_real_attribute("/run", "time", info.time);
  file.set_integer_attribute("/run", "step", info.step);
  file.set_string_attribute("/run", "case_name", info.case_name);
  file.set_string_attribute("/run", "case_text", info.case_text);

  for (const auto& [name, values] : extras.real) file.write_array("/" + name, values);
  for (const auto& [name, values] : extras.integer) file.write_array("/" + name, values);
  std::vector<char> image = file.image();
  file.close();
  return image;
}

// One dataset of `map`, or the message of RestartExtras::real_values.
template <typename Map>
const typename Map::mapped_type& values_of(const Map& map, const std::string& name,
                                           const std::string& file, std::string_view why,
                                           std::ptrdiff_t length) {
  const std::string where = file.empty() ? "" : file + ": ";
  const auto it = map.find(name);
  if (it == map.end()) {
    throw InputError(fmt::format("{}dataset /{} is missing{}", where, name, why));
  }
  if (length >= 0 && it->second.size() != static_cast<std::size_t>(length)) {
    throw InputError(fmt::format("{}dataset /{} has {} values, expected {}{}", where, name,
                                 it->second.size(), length, why));
  }
  return it->second;
}

}  // namespace

const std::vector<double>& RestartExtras::real_values(const std::string& name,
                                                      const std::string& file, std::string_view why,
                                                      std::ptrdiff_t length) const {
  return values_of(real, name, file, why, length);
}

const std::vector<std::int64_t>& RestartExtras::integer_values(const std::string& name,
                                                               const std::string& file,
                                                               std::string_view why,
                                                               std::ptrdiff_t length) const {
  return values_of(integer, name, file, why, length);
}

void write_restart(const std::filesystem::path& path, const dem::ParticleStore<2>& particles,
                   const RestartInfo& info, const RestartExtras& extras) {
  for (const auto& [name, values] : extras.real) check_extra_name(path, name);
  for (const auto& [name, values] : extras.integer) {
    check_extra_name(path, name);
    if (extras.real.contains(name)) {
      throw Error(
          fmt::format("{}: restart extra '{}' is both real and integer", path.string(), name));
    }
  }

  // Made whole in memory first: a refused write (a full disk) is then one of ember's own writes,
  // which says the file and the cause, and HDF5 never holds a half-written file.
  const std::vector<char> image = restart_image(path, particles, info, extras);
  write_file_atomically(path, [&](std::ostream& out) {
    out.write(image.data(), static_cast<std::streamsize>(image.size()));
  });
}

RestartData read_restart(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) {
    throw InputError(fmt::format("{}: restart file not found", path.string()));
  }
  const auto unreadable = [&](const std::string& why) {
    return InputError(
        fmt::format("{}: not a readable ember restart file (HDF5 error: {})", path.string(), why));
  };
  try {
    const Hdf5File file = Hdf5File::open(path);
    try {
      return read_checked(file);
    } catch (const Hdf5Error& e) {
      throw unreadable(e.what());  // damage past the superblock: say where
    }
  } catch (const Hdf5Error& e) {
    throw unreadable(e.library_message());
  }
}

}  // namespace ember::io
