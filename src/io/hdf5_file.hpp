// A small, safe face of the HDF5 C library for ember's restart and checkpoint files: named 1D
// arrays of doubles or 64-bit integers in groups, and scalar attributes. Handles are closed by
// RAII; HDF5's own error printing is silenced and its message is carried in the exception.
//
// Object paths are absolute, '/'-separated ("/particles/x"); groups on the way are created when
// writing. The HDF5 headers stay out of this header so that users of ember_io need not see them.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace ember::io {

// A failure inside the HDF5 library. what() is "<action>: <HDF5's words>".
class Hdf5Error : public Error {
 public:
  Hdf5Error(const std::string& action, std::string library_message);
  // HDF5's own description: the outermost and the innermost entries of its error stack.
  [[nodiscard]] const std::string& library_message() const { return library_message_; }

 private:
  std::string library_message_;
};

class Hdf5File {
 public:
  enum class Kind { group, dataset, other };
  struct Child {
    std::string name;
    Kind kind = Kind::other;
  };

  // A new file (replacing any there). Attributes of its groups may exceed HDF5's 64 KiB compact
  // limit (dense storage): a case text can be long.
  [[nodiscard]] static Hdf5File create(const std::filesystem::path& path);
  // A new file in memory only (HDF5's core driver, no backing store); `name` is for messages.
  // image() gives its bytes, for ember's own writer (write_file_atomically), which says why a
  // write failed (HDF5's errors do not carry errno) and leaves HDF5 nothing half-written (HDF5
  // 1.10 crashes at exit after a write failed inside H5Fclose, as on a full disk). Costs the
  // file's size in memory, twice while image() copies it.
  [[nodiscard]] static Hdf5File create_in_memory(const std::filesystem::path& name);
  // An existing file, read-only or read-write. Throws Hdf5Error if HDF5 cannot open it.
  [[nodiscard]] static Hdf5File open(const std::filesystem::path& path, bool writable = false);

  Hdf5File(Hdf5File&& other) noexcept;
  Hdf5File& operator=(Hdf5File&& other) noexcept;
  Hdf5File(const Hdf5File&) = delete;
  Hdf5File& operator=(const Hdf5File&) = delete;
  ~Hdf5File();

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

  // The whole file as it would be on disk (after flushing HDF5's caches into it).
  [[nodiscard]] std::vector<char> image() const;
  // Writes what HDF5 still holds in memory and closes the file; throws Hdf5Error if that fails.
  // The destructor closes too, but cannot report.
  void close();

  // Whether a group or dataset exists at `object_path` (false if a group on the way is missing).
  [[nodiscard]] bool exists(const std::string& object_path) const;
  // The links directly inside a group, in name order.
  [[nodiscard]] std::vector<Child> children(const std::string& group_path) const;
  // Removes the link to a group or dataset (the space is not reclaimed: a tool for tests/repair).
  void remove(const std::string& object_path);

  // 1D arrays. Writing replaces nothing: the dataset must not exist yet.
  void write_array(const std::string& dataset_path, std::span<const double> values);
  void write_array(const std::string& dataset_path, std::span<const std::int64_t> values);
  // Reading checks the rank (1) and the kind of number, throwing ember::InputError naming the
  // file and the dataset if they are wrong; integers of any width and floats convert.
  [[nodiscard]] std::size_t array_length(const std::string& dataset_path) const;
  [[nodiscard]] bool is_integer_array(const std::string& dataset_path) const;
  [[nodiscard]] std::vector<double> read_real_array(const std::string& dataset_path) const;
  [[nodiscard]] std::vector<std::int64_t> read_integer_array(const std::string& dataset_path) const;

  // Scalar attributes of a group or dataset (a missing group is created); replacing is allowed.
  void set_real_attribute(const std::string& object_path, const std::string& name, double value);
  void set_integer_attribute(const std::string& object_path, const std::string& name,
                             std::int64_t value);
  void set_string_attribute(const std::string& object_path, const std::string& name,
                            const std::string& value);
  [[nodiscard]] bool has_attribute(const std::string& object_path, const std::string& name) const;
  // Reading checks the kind (ember::InputError naming the file, object and attribute).
  [[nodiscard]] double read_real_attribute(const std::string& object_path,
                                           const std::string& name) const;
  [[nodiscard]] std::int64_t read_integer_attribute(const std::string& object_path,
                                                    const std::string& name) const;
  [[nodiscard]] std::string read_string_attribute(const std::string& object_path,
                                                  const std::string& name) const;

 private:
  Hdf5File(std::int64_t file_id, std::filesystem::path path);
  std::int64_t open_object_for_attribute(const std::string& object_path);

  std::int64_t id_ = -1;  // hid_t of the file
  std::filesystem::path path_;
};

}  // namespace ember::io
