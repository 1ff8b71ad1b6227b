#pragma once
// The loaders take files: each input is written to one scratch file (on tmpfs, fast enough for
// libFuzzer's thousands of runs a second) and loaded from there.
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace tangle::fuzz {

inline std::filesystem::path scratchFile(const char* name) {
  static const auto dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("tangle_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir / name;
}

inline std::filesystem::path writeInput(const char* name, const std::uint8_t* data, std::size_t size) {
  const auto file = scratchFile(name);
  std::ofstream(file, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return file;
}

}  // namespace tangle::fuzz
