// Shared by the libFuzzer targets: a private folder per fuzzing process, and writing the input
// there as a file (ember's loaders read files by name).
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace ember::fuzz {

// <tmp>/ember_fuzz_<name>_<pid>, made on first use (libFuzzer's -jobs/-workers run several
// processes side by side: each has its own).
inline const std::filesystem::path& work_folder(const std::string& name) {
  static const std::filesystem::path folder = [&] {
    const auto f = std::filesystem::temp_directory_path() /
                   ("ember_fuzz_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::create_directories(f);
    return f;
  }();
  return folder;
}

inline void write_input(const std::filesystem::path& path, const std::uint8_t* data,
                        std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

}  // namespace ember::fuzz
