#include "core/atomic_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <streambuf>
#include <utility>

namespace ember {
namespace {

// Closes a file descriptor on scope exit unless release()d (the close is then checked).
class FdGuard {
 public:
  explicit FdGuard(int fd) : fd_(fd) {}
  ~FdGuard() {
    if (fd_ >= 0) ::close(fd_);
  }
  FdGuard(const FdGuard&) = delete;
  FdGuard& operator=(const FdGuard&) = delete;
  [[nodiscard]] int get() const { return fd_; }
  int release() { return std::exchange(fd_, -1); }

 private:
  int fd_;
};

// A stream buffer that writes to a file descriptor and keeps the errno of the first refused
// write (std::ofstream only says that something failed, not what).
class FdStreamBuf : public std::streambuf {
 public:
  explicit FdStreamBuf(int fd) : fd_(fd) { setp(buffer_.data(), buffer_.data() + buffer_.size()); }
  [[nodiscard]] int error_number() const { return error_number_; }

 protected:
  int_type overflow(int_type c) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    if (n < static_cast<std::streamsize>(buffer_.size())) return std::streambuf::xsputn(s, n);
    // Large blocks (binary arrays) go straight out, without a copy.
    if (!drain() || !write_all(s, static_cast<std::size_t>(n))) return 0;
    return n;
  }
  int sync() override { return drain() ? 0 : -1; }

 private:
  bool drain() {
    const auto n = static_cast<std::size_t>(pptr() - pbase());
    setp(buffer_.data(), buffer_.data() + buffer_.size());
    return write_all(buffer_.data(), n);
  }
  bool write_all(const char* data, std::size_t n) {
    if (error_number_ != 0) return false;
    error_number_ = write_fully(fd_, std::string_view(data, n));
    return error_number_ == 0;
  }

  int fd_;
  int error_number_ = 0;
  std::array<char, 1 << 16> buffer_{};
};

void remove_quietly(const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::remove(path, ec);
}

// fsync(tmp), rename(tmp, path), fsync(folder): the data is on the disk before the name points
// to it, and the new name is on the disk before we return (POSIX says nothing of the order in
// which a crash would keep them otherwise).
void fsync_and_rename(const std::filesystem::path& tmp, const std::filesystem::path& path) {
  {
    FdGuard fd(::open(tmp.c_str(), O_RDONLY | O_CLOEXEC));
    if (fd.get() < 0 || ::fsync(fd.get()) != 0) {
      const int error = errno;
      remove_quietly(tmp);
      throw WriteError(path, error);
    }
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int error = errno;
    remove_quietly(tmp);
    throw WriteError(path, error, "renaming the temporary to it");
  }
  const std::filesystem::path folder = path.parent_path().empty() ? "." : path.parent_path();
  FdGuard dir(::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  // Some file systems cannot fsync a folder (EINVAL): the rename is then as safe as they make it.
  if (dir.get() >= 0 && ::fsync(dir.get()) != 0 && errno != EINVAL) {
    const int error = errno;
    throw WriteError(error, fmt::format("'{}' is written, but syncing its folder failed: {}; the "
                                        "new file may not survive a power cut",
                                        path.string(), write_failure_cause(error)));
  }
}

}  // namespace

int write_fully(int fd, std::string_view bytes) noexcept {
  while (!bytes.empty()) {
    const ssize_t written = ::write(fd, bytes.data(), bytes.size());
    if (written < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    bytes.remove_prefix(static_cast<std::size_t>(written));
  }
  return 0;
}

std::string write_failure_cause(int error_number) {
  switch (error_number) {
    case ENOSPC:
      return "no space left on device (ENOSPC): the file system is full; free some space or "
             "write to another folder";
    case EDQUOT:
      return "disk quota exceeded (EDQUOT): your quota on this file system is used up; free "
             "some space or write to another folder";
    case EFBIG:
      return "file too large (EFBIG): the process's file size limit (ulimit -f) or the file "
             "system's largest file size was reached";
    case EIO:
      return "input/output error (EIO): the disk or the network file system failed; check the "
             "device (dmesg) before going on";
    case EROFS:
      return "read-only file system (EROFS): write to another folder";
    case EACCES:
    case EPERM:
      return fmt::format("{} ({}): the folder does not let you write", std::strerror(error_number),
                         error_number == EACCES ? "EACCES" : "EPERM");
    default:
      return fmt::format("{} (errno {})", std::strerror(error_number), error_number);
  }
}

WriteError::WriteError(const std::filesystem::path& path, int error_number, std::string_view doing)
    : Error(fmt::format("cannot write '{}'{}: {}; any earlier '{}' is left as it was",
                        path.string(), doing.empty() ? "" : fmt::format(" ({})", doing),
                        write_failure_cause(error_number), path.filename().string())),
      error_number_(error_number) {}

WriteError::WriteError(int error_number, const std::string& message)
    : Error(message), error_number_(error_number) {}

std::filesystem::path atomic_temporary_path(const std::filesystem::path& path) {
  return path.parent_path() / fmt::format(".{}.tmp{}", path.filename().string(), ::getpid());
}

void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write) {
  write_path_atomically(path, [&](const std::filesystem::path& tmp) {
    FdGuard fd(::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666));
    if (fd.get() < 0) throw WriteError(path, errno, "creating its temporary");
    FdStreamBuf buffer(fd.get());
    std::ostream out(&buffer);
    write(out);
    out.flush();
    if (buffer.error_number() != 0) throw WriteError(path, buffer.error_number());
    if (!out)
      throw Error(fmt::format("cannot write '{}': the writer's stream failed", path.string()));
    // close() can report what a network file system only found out at the end.
    if (::close(fd.release()) != 0) throw WriteError(path, errno);
  });
}

void write_path_atomically(const std::filesystem::path& path,
                           const std::function<void(const std::filesystem::path&)>& write) {
  const auto tmp = atomic_temporary_path(path);
  try {
    write(tmp);
  } catch (...) {
    remove_quietly(tmp);
    throw;
  }
  fsync_and_rename(tmp, path);
}

}  // namespace ember
