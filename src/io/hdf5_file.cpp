#include "io/hdf5_file.hpp"

#include <fmt/format.h>
#include <hdf5.h>

#include <algorithm>
#include <cstdint>
#include <string_view>
#include <type_traits>
#include <utility>

namespace ember::io {
namespace {

static_assert(std::is_same_v<hid_t, std::int64_t>, "Hdf5File keeps hid_t in a std::int64_t");

// Turns HDF5's automatic error printing off for one call into the library and restores what
// was there afterwards: ember reports errors itself, with the file name.
class QuietErrors {
 public:
  QuietErrors() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

// The outermost entry of HDF5's error stack says what failed, the innermost says why.
std::string take_error_stack() {
  std::vector<std::string> entries;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_DOWNWARD,
      [](unsigned, const H5E_error2_t* e, void* out) -> herr_t {
        static_cast<std::vector<std::string>*>(out)->emplace_back(e->desc ? e->desc : "");
        return 0;
      },
      &entries);
  H5Eclear2(H5E_DEFAULT);
  if (entries.empty()) return "unknown error";
  if (entries.size() == 1 || entries.front() == entries.back()) return entries.front();
  return entries.front() + ": " + entries.back();
}

template <typename T>
T check(T result, const std::string& action) {
  if (result < 0) throw Hdf5Error(action, take_error_stack());
  return result;
}

// Bob Jenkins' lookup3 hash (hashlittle, byte by byte), which HDF5 uses for its metadata
// checksums (H5_checksum_lookup3 in HDF5's H5checksum.c; the file format specification,
// "Superblock", version 2 and 3: "Superblock Checksum").
std::uint32_t lookup3(const unsigned char* k, std::size_t length) {
  const auto rot = [](std::uint32_t x, int n) { return (x << n) ^ (x >> (32 - n)); };
  std::uint32_t a = 0xdeadbeef + static_cast<std::uint32_t>(length);
  std::uint32_t b = a;
  std::uint32_t c = a;
  const auto word = [&](std::size_t at, std::size_t n) {  // n bytes from k[at], little-endian
    std::uint32_t w = 0;
    for (std::size_t i = 0; i < n; ++i) w += static_cast<std::uint32_t>(k[at + i]) << (8 * i);
    return w;
  };
  while (length > 12) {
    a += word(0, 4);
    b += word(4, 4);
    c += word(8, 4);
    a -= c, a ^= rot(c, 4), c += b;
    b -= a, b ^= rot(a, 6), a += c;
    c -= b, c ^= rot(b, 8), b += a;
    a -= c, a ^= rot(c, 16), c += b;
    b -= a, b ^= rot(a, 19), a += c;
    c -= b, c ^= rot(b, 4), b += a;
    length -= 12;
    k += 12;
  }
  if (length == 0) return c;
  a += word(0, std::min<std::size_t>(length, 4));
  if (length > 4) b += word(4, std::min<std::size_t>(length - 4, 4));
  if (length > 8) c += word(8, length - 8);
  c ^= b, c -= rot(b, 14);
  a ^= c, a -= rot(c, 11);
  b ^= a, b -= rot(a, 25);
  c ^= b, c -= rot(b, 16);
  a ^= c, a -= rot(c, 4);
  b ^= a, b -= rot(a, 14);
  c ^= b, c -= rot(b, 24);
  return c;
}

// H5Fget_file_image (HDF5 1.10) clears the superblock's "open for writing" flags in the image it
// returns but leaves the checksum computed with them set, so that HDF5 then refuses the file
// ("incorrect metadata checksum"): recompute it. Superblock versions 2 and 3 at offset 0:
// signature (8), version, size of offsets O, size of lengths, flags, four addresses of O bytes,
// then the checksum of all that, little-endian.
void fix_superblock_checksum(std::vector<char>& image) {
  constexpr std::string_view signature = "\x89HDF\r\n\x1a\n";
  if (image.size() < 12 || std::string_view(image.data(), 8) != signature) return;
  const auto version = static_cast<unsigned char>(image[8]);
  const auto offsets = static_cast<std::size_t>(static_cast<unsigned char>(image[9]));
  const std::size_t covered = 12 + 4 * offsets;
  if ((version != 2 && version != 3) || image.size() < covered + 4) return;
  const std::uint32_t sum = lookup3(reinterpret_cast<const unsigned char*>(image.data()), covered);
  for (std::size_t i = 0; i < 4; ++i)
    image[covered + i] = static_cast<char>((sum >> (8 * i)) & 0xff);
}

// One HDF5 identifier, closed by the function that matches its kind.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, -1)), close_(other.close_) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle& operator=(Handle&&) = delete;
  [[nodiscard]] hid_t get() const { return id_; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

Handle open_object(hid_t file, const std::string& object_path, const std::string& action) {
  return {check(H5Oopen(file, object_path.c_str(), H5P_DEFAULT), action), H5Oclose};
}

// Property lists ember writes with: groups made on the way, attributes in dense storage so that
// none is limited to 64 KiB (that needs the HDF5 1.8 file format at least).
Handle link_create_plist() {
  Handle lcpl(check(H5Pcreate(H5P_LINK_CREATE), "creating a property list"), H5Pclose);
  check(H5Pset_create_intermediate_group(lcpl.get(), 1), "setting a property list");
  check(H5Pset_char_encoding(lcpl.get(), H5T_CSET_UTF8), "setting a property list");
  return lcpl;
}

Handle group_create_plist() {
  Handle gcpl(check(H5Pcreate(H5P_GROUP_CREATE), "creating a property list"), H5Pclose);
  check(H5Pset_attr_phase_change(gcpl.get(), 0, 0), "setting a property list");
  return gcpl;
}

template <typename T>
void write_1d(hid_t file, const std::string& dataset_path, std::span<const T> values,
              hid_t file_type, hid_t memory_type) {
  const std::string action = fmt::format("writing dataset '{}'", dataset_path);
  const hsize_t dims[1] = {values.size()};
  Handle space(check(H5Screate_simple(1, dims, nullptr), action), H5Sclose);
  const Handle lcpl = link_create_plist();
  Handle dataset(check(H5Dcreate2(file, dataset_path.c_str(), file_type, space.get(), lcpl.get(),
                                  H5P_DEFAULT, H5P_DEFAULT),
                       action),
                 H5Dclose);
  if (!values.empty()) {
    check(H5Dwrite(dataset.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
          action);
  }
}

struct ArrayShape {
  std::size_t length = 0;
  H5T_class_t type_class = H5T_NO_CLASS;
};

ArrayShape array_shape(hid_t dataset, const std::filesystem::path& file,
                       const std::string& dataset_path, const std::string& action) {
  Handle space(check(H5Dget_space(dataset), action), H5Sclose);
  const int rank = check(H5Sget_simple_extent_ndims(space.get()), action);
  if (rank != 1) {
    throw InputError(fmt::format("{}: dataset '{}' has {} dimensions, expected 1", file.string(),
                                 dataset_path, rank));
  }
  hsize_t dims[1] = {0};
  check(H5Sget_simple_extent_dims(space.get(), dims, nullptr), action);
  Handle type(check(H5Dget_type(dataset), action), H5Tclose);
  return {static_cast<std::size_t>(dims[0]), H5Tget_class(type.get())};
}

template <typename T>
std::vector<T> read_1d(hid_t file, const std::filesystem::path& file_path,
                       const std::string& dataset_path, hid_t memory_type, bool want_integer) {
  const std::string action = fmt::format("reading dataset '{}'", dataset_path);
  Handle dataset(check(H5Dopen2(file, dataset_path.c_str(), H5P_DEFAULT), action), H5Dclose);
  const ArrayShape shape = array_shape(dataset.get(), file_path, dataset_path, action);
  const bool ok = want_integer ? shape.type_class == H5T_INTEGER
                               : (shape.type_class == H5T_FLOAT || shape.type_class == H5T_INTEGER);
  if (!ok) {
    throw InputError(fmt::format("{}: dataset '{}' does not hold {}", file_path.string(),
                                 dataset_path, want_integer ? "integers" : "numbers"));
  }
  std::vector<T> values(shape.length);
  if (!values.empty()) {
    check(H5Dread(dataset.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
          action);
  }
  return values;
}

std::string kind_error(const std::filesystem::path& file, const std::string& object_path,
                       const std::string& name, const char* expected) {
  return fmt::format("{}: attribute '{}' of '{}' is not {}", file.string(), name, object_path,
                     expected);
}

// Opens a scalar (one-element) attribute and checks that `accept` takes its type class.
Handle open_scalar_attribute(hid_t file, const std::filesystem::path& file_path,
                             const std::string& object_path, const std::string& name,
                             bool (*accept)(H5T_class_t), const char* expected) {
  const std::string action = fmt::format("reading attribute '{}' of '{}'", name, object_path);
  Handle attribute(
      check(H5Aopen_by_name(file, object_path.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
            action),
      H5Aclose);
  Handle space(check(H5Aget_space(attribute.get()), action), H5Sclose);
  Handle type(check(H5Aget_type(attribute.get()), action), H5Tclose);
  if (H5Sget_simple_extent_npoints(space.get()) != 1 || !accept(H5Tget_class(type.get()))) {
    throw InputError(kind_error(file_path, object_path, name, expected));
  }
  return attribute;
}

}  // namespace

Hdf5Error::Hdf5Error(const std::string& action, std::string library_message)
    : Error(action + ": " + library_message), library_message_(std::move(library_message)) {}

Hdf5File::Hdf5File(std::int64_t file_id, std::filesystem::path path)
    : id_(file_id), path_(std::move(path)) {}

Hdf5File::Hdf5File(Hdf5File&& other) noexcept
    : id_(std::exchange(other.id_, -1)), path_(std::move(other.path_)) {}

Hdf5File& Hdf5File::operator=(Hdf5File&& other) noexcept {
  if (this != &other) {
    if (id_ >= 0) H5Fclose(id_);
    id_ = std::exchange(other.id_, -1);
    path_ = std::move(other.path_);
  }
  return *this;
}

Hdf5File::~Hdf5File() {
  if (id_ >= 0) {
    const QuietErrors quiet;
    H5Fclose(id_);
  }
}

void Hdf5File::close() {
  if (id_ < 0) return;
  const QuietErrors quiet;
  // The identifier is given up even when closing fails: it cannot be closed twice.
  check(H5Fclose(std::exchange(id_, -1)), fmt::format("closing '{}'", path_.string()));
}

namespace {

// `in_memory`: the core driver without a backing store, growing 1 MiB at a time.
hid_t create_file(const std::filesystem::path& path, bool in_memory) {
  const std::string action = fmt::format("creating '{}'", path.string());
  Handle fcpl(check(H5Pcreate(H5P_FILE_CREATE), action), H5Pclose);
  check(H5Pset_attr_phase_change(fcpl.get(), 0, 0), action);
  Handle fapl(check(H5Pcreate(H5P_FILE_ACCESS), action), H5Pclose);
  check(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_LATEST), action);
  if (in_memory) check(H5Pset_fapl_core(fapl.get(), std::size_t{1} << 20, 0), action);
  return check(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()), action);
}

}  // namespace

Hdf5File Hdf5File::create(const std::filesystem::path& path) {
  const QuietErrors quiet;
  return {create_file(path, false), path};
}

Hdf5File Hdf5File::create_in_memory(const std::filesystem::path& name) {
  const QuietErrors quiet;
  return {create_file(name, true), name};
}

std::vector<char> Hdf5File::image() const {
  const QuietErrors quiet;
  const std::string action = fmt::format("taking the image of '{}'", path_.string());
  check(H5Fflush(id_, H5F_SCOPE_GLOBAL), action);
  const ssize_t size = check(H5Fget_file_image(id_, nullptr, 0), action);
  std::vector<char> bytes(static_cast<std::size_t>(size));
  check(H5Fget_file_image(id_, bytes.data(), bytes.size()), action);
  fix_superblock_checksum(bytes);
  return bytes;
}

Hdf5File Hdf5File::open(const std::filesystem::path& path, bool writable) {
  const QuietErrors quiet;
  const std::string action = fmt::format("opening '{}'", path.string());
  return {
      check(H5Fopen(path.c_str(), writable ? H5F_ACC_RDWR : H5F_ACC_RDONLY, H5P_DEFAULT), action),
      path};
}

bool Hdf5File::exists(const std::string& object_path) const {
  const QuietErrors quiet;
  if (object_path == "/") return true;
  // H5Lexists fails on a missing group on the way, so test each prefix in turn.
  for (std::size_t end = object_path.find('/', 1);; end = object_path.find('/', end + 1)) {
    const std::string prefix = object_path.substr(0, end);
    const htri_t found = H5Lexists(id_, prefix.c_str(), H5P_DEFAULT);
    if (found <= 0) {
      H5Eclear2(H5E_DEFAULT);
      return false;
    }
    if (end == std::string::npos) return true;
  }
}

std::vector<Hdf5File::Child> Hdf5File::children(const std::string& group_path) const {
  const QuietErrors quiet;
  const std::string action = fmt::format("listing group '{}'", group_path);
  Handle group(check(H5Gopen2(id_, group_path.c_str(), H5P_DEFAULT), action), H5Gclose);
  H5G_info_t info;
  check(H5Gget_info(group.get(), &info), action);
  std::vector<Child> out;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t length = check(H5Lget_name_by_idx(group.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i,
                                                    nullptr, 0, H5P_DEFAULT),
                                 action);
    std::string name(static_cast<std::size_t>(length) + 1, '\0');
    check(H5Lget_name_by_idx(group.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(),
                             name.size(), H5P_DEFAULT),
          action);
    name.resize(static_cast<std::size_t>(length));
    const Handle object = open_object(group.get(), name, action);
    const H5I_type_t type = H5Iget_type(object.get());
    out.push_back({name, type == H5I_GROUP     ? Kind::group
                         : type == H5I_DATASET ? Kind::dataset
                                               : Kind::other});
  }
  return out;
}

void Hdf5File::remove(const std::string& object_path) {
  const QuietErrors quiet;
  check(H5Ldelete(id_, object_path.c_str(), H5P_DEFAULT),
        fmt::format("removing '{}'", object_path));
}

void Hdf5File::write_array(const std::string& dataset_path, std::span<const double> values) {
  const QuietErrors quiet;
  write_1d(id_, dataset_path, values, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE);
}

void Hdf5File::write_array(const std::string& dataset_path, std::span<const std::int64_t> values) {
  const QuietErrors quiet;
  write_1d(id_, dataset_path, values, H5T_STD_I64LE, H5T_NATIVE_INT64);
}

std::size_t Hdf5File::array_length(const std::string& dataset_path) const {
  const QuietErrors quiet;
  const std::string action = fmt::format("reading dataset '{}'", dataset_path);
  Handle dataset(check(H5Dopen2(id_, dataset_path.c_str(), H5P_DEFAULT), action), H5Dclose);
  return array_shape(dataset.get(), path_, dataset_path, action).length;
}

bool Hdf5File::is_integer_array(const std::string& dataset_path) const {
  const QuietErrors quiet;
  const std::string action = fmt::format("reading dataset '{}'", dataset_path);
  Handle dataset(check(H5Dopen2(id_, dataset_path.c_str(), H5P_DEFAULT), action), H5Dclose);
  return array_shape(dataset.get(), path_, dataset_path, action).type_class == H5T_INTEGER;
}

std::vector<double> Hdf5File::read_real_array(const std::string& dataset_path) const {
  const QuietErrors quiet;
  return read_1d<double>(id_, path_, dataset_path, H5T_NATIVE_DOUBLE, false);
}

std::vector<std::int64_t> Hdf5File::read_integer_array(const std::string& dataset_path) const {
  const QuietErrors quiet;
  return read_1d<std::int64_t>(id_, path_, dataset_path, H5T_NATIVE_INT64, true);
}

std::int64_t Hdf5File::open_object_for_attribute(const std::string& object_path) {
  if (!exists(object_path)) {
    const Handle lcpl = link_create_plist();
    const Handle gcpl = group_create_plist();
    Handle group(check(H5Gcreate2(id_, object_path.c_str(), lcpl.get(), gcpl.get(), H5P_DEFAULT),
                       fmt::format("creating group '{}'", object_path)),
                 H5Gclose);
  }
  return check(H5Oopen(id_, object_path.c_str(), H5P_DEFAULT),
               fmt::format("opening '{}'", object_path));
}

namespace {

void write_scalar_attribute(hid_t object, const std::string& object_path, const std::string& name,
                            hid_t file_type, hid_t memory_type, const void* value) {
  const std::string action = fmt::format("writing attribute '{}' of '{}'", name, object_path);
  if (check(H5Aexists(object, name.c_str()), action) > 0) {
    check(H5Adelete(object, name.c_str()), action);
  }
  Handle space(check(H5Screate(H5S_SCALAR), action), H5Sclose);
  Handle attribute(
      check(H5Acreate2(object, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
            action),
      H5Aclose);
  check(H5Awrite(attribute.get(), memory_type, value), action);
}

}  // namespace

void Hdf5File::set_real_attribute(const std::string& object_path, const std::string& name,
                                  double value) {
  const QuietErrors quiet;
  Handle object(open_object_for_attribute(object_path), H5Oclose);
  write_scalar_attribute(object.get(), object_path, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                         &value);
}

void Hdf5File::set_integer_attribute(const std::string& object_path, const std::string& name,
                                     std::int64_t value) {
  const QuietErrors quiet;
  Handle object(open_object_for_attribute(object_path), H5Oclose);
  write_scalar_attribute(object.get(), object_path, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &value);
}

void Hdf5File::set_string_attribute(const std::string& object_path, const std::string& name,
                                    const std::string& value) {
  const QuietErrors quiet;
  Handle object(open_object_for_attribute(object_path), H5Oclose);
  // Fixed-length UTF-8, padded with nulls (HDF5 refuses a size of 0: an empty string takes 1).
  const std::string action = fmt::format("writing attribute '{}' of '{}'", name, object_path);
  Handle type(check(H5Tcopy(H5T_C_S1), action), H5Tclose);
  check(H5Tset_size(type.get(), std::max<std::size_t>(value.size(), 1)), action);
  check(H5Tset_strpad(type.get(), H5T_STR_NULLPAD), action);
  check(H5Tset_cset(type.get(), H5T_CSET_UTF8), action);
  std::string padded = value;
  padded.resize(std::max<std::size_t>(value.size(), 1), '\0');
  write_scalar_attribute(object.get(), object_path, name, type.get(), type.get(), padded.data());
}

bool Hdf5File::has_attribute(const std::string& object_path, const std::string& name) const {
  const QuietErrors quiet;
  if (!exists(object_path)) return false;
  const htri_t found = H5Aexists_by_name(id_, object_path.c_str(), name.c_str(), H5P_DEFAULT);
  if (found < 0) H5Eclear2(H5E_DEFAULT);
  return found > 0;
}

double Hdf5File::read_real_attribute(const std::string& object_path,
                                     const std::string& name) const {
  const QuietErrors quiet;
  // Integers convert to double; strings do not.
  const Handle attribute = open_scalar_attribute(
      id_, path_, object_path, name,
      [](H5T_class_t c) { return c == H5T_FLOAT || c == H5T_INTEGER; }, "a number");
  double value = 0.0;
  check(H5Aread(attribute.get(), H5T_NATIVE_DOUBLE, &value),
        fmt::format("reading attribute '{}' of '{}'", name, object_path));
  return value;
}

std::int64_t Hdf5File::read_integer_attribute(const std::string& object_path,
                                              const std::string& name) const {
  const QuietErrors quiet;
  const Handle attribute = open_scalar_attribute(
      id_, path_, object_path, name, [](H5T_class_t c) { return c == H5T_INTEGER; }, "an integer");
  std::int64_t value = 0;
  check(H5Aread(attribute.get(), H5T_NATIVE_INT64, &value),
        fmt::format("reading attribute '{}' of '{}'", name, object_path));
  return value;
}

std::string Hdf5File::read_string_attribute(const std::string& object_path,
                                            const std::string& name) const {
  const QuietErrors quiet;
  const std::string action = fmt::format("reading attribute '{}' of '{}'", name, object_path);
  const Handle attribute = open_scalar_attribute(
      id_, path_, object_path, name, [](H5T_class_t c) { return c == H5T_STRING; }, "a string");
  Handle file_type(check(H5Aget_type(attribute.get()), action), H5Tclose);
  // Both kinds HDF5 has: variable length (h5py's default) and fixed length (what ember writes).
  if (check(H5Tis_variable_str(file_type.get()), action) > 0) {
    Handle memory_type(check(H5Tcopy(H5T_C_S1), action), H5Tclose);
    check(H5Tset_size(memory_type.get(), H5T_VARIABLE), action);
    // HDF5 converts no string between character sets: read in the file's own.
    check(H5Tset_cset(memory_type.get(), H5Tget_cset(file_type.get())), action);
    char* text = nullptr;
    check(H5Aread(attribute.get(), memory_type.get(), &text), action);
    std::string value = text ? text : "";
    H5free_memory(text);
    return value;
  }
  std::string value(H5Tget_size(file_type.get()), '\0');
  check(H5Aread(attribute.get(), file_type.get(), value.data()), action);
  value.resize(value.find('\0') == std::string::npos ? value.size() : value.find('\0'));
  return value;
}

}  // namespace ember::io
