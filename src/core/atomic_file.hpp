// Files are written whole or not at all: write to a temporary in the same folder, flush, fsync,
// then rename over the target (rename is atomic on POSIX file systems).
#pragma once

#include <filesystem>
#include <functional>
#include <ostream>
#include <string_view>

namespace ember {

// Calls write(stream) on a temporary beside `path`, then renames it to `path`.
// Throws ember::Error (naming the path) if anything fails; the target is then untouched.
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write);

// For writers that need a file name (HDF5): write(tmp_path) creates the file, then it is
// fsynced and renamed to `path`.
void write_path_atomically(const std::filesystem::path& path,
                           const std::function<void(const std::filesystem::path&)>& write);

}  // namespace ember
