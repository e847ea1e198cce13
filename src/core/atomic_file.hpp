// Files are written whole or not at all: write to a temporary in the same folder, fsync it,
// rename it over the target (rename is atomic on POSIX file systems), then fsync the folder so
// that the rename itself survives a power cut.
//
// A write the operating system refuses (a full disk, a quota, a file size limit, a failing
// device) throws ember::WriteError naming the target file and the cause in words, with what to
// do; the temporary is removed and the target is left as it was.
#pragma once

#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <string_view>

#include "core/error.hpp"

namespace ember {

// What errno `error_number` means for a file being written, in words a user can act on:
// "no space left on device (ENOSPC): the file system is full; free some space or write to
// another folder". Known: ENOSPC, EDQUOT, EFBIG, EIO, EROFS, EACCES, EPERM; others: strerror.
[[nodiscard]] std::string write_failure_cause(int error_number);

// write(2) of all of `bytes` to `fd`, going on after EINTR and partial writes: 0 when all is
// written, else the errno of the refused write (for write_failure_cause). Async-signal-safe.
[[nodiscard]] int write_fully(int fd, std::string_view bytes) noexcept;

// A file that could not be written because the operating system refused: what() is
// "cannot write '<path>': <write_failure_cause> (the earlier '<name>' is unchanged)".
class WriteError : public Error {
 public:
  WriteError(const std::filesystem::path& path, int error_number, std::string_view doing = "");
  // Any other message about a refused write.
  WriteError(int error_number, const std::string& message);
  [[nodiscard]] int error_number() const { return error_number_; }

 private:
  int error_number_;
};

// Calls write(stream) on a temporary beside `path`, then renames it to `path`. The stream
// writes straight to the file descriptor, so that a refused write is seen with its errno.
// Throws WriteError when the system refuses a write, fsync or rename; an exception from
// `write` passes through. Either way the target is untouched and the temporary removed.
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write);

// For writers that need a file name (a library that writes the file itself): write(tmp_path)
// creates and closes the file, then it is fsynced and renamed to `path`, and the folder fsynced.
// How a refused write inside `write` is reported is up to it; HDF5 files are made in memory and
// written with write_file_atomically instead (io/hdf5_file.hpp, Hdf5File::create_in_memory).
void write_path_atomically(const std::filesystem::path& path,
                           const std::function<void(const std::filesystem::path&)>& write);

// The temporary name write_*_atomically uses for `path` in this process:
// "<folder>/.<name>.tmp<pid>". Never taken for the file itself (a leading dot, a suffix).
[[nodiscard]] std::filesystem::path atomic_temporary_path(const std::filesystem::path& path);

}  // namespace ember
