#pragma once
/// \file
/// \brief The one error type of bad scene, problem and data files.

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace tangle::scene {

/// \brief A file that cannot be used. The message names the file, the field and, where
///        known, the line: "problems/x.yaml:12: obstacles[0].shape.size: must be positive";
///        what() is one printable line of at most a few hundred characters, whatever the file
///        holds (util::printableLine).
class SceneError : public std::runtime_error {
 public:
  /// \brief `line` is 1-based; 0 when the line is unknown.
  SceneError(const std::filesystem::path& file, int line, const std::string& field, const std::string& message);

  [[nodiscard]] const std::filesystem::path& file() const { return file_; }
  [[nodiscard]] int line() const { return line_; }
  [[nodiscard]] const std::string& field() const { return field_; }
  [[nodiscard]] const std::string& message() const { return message_; }

 private:
  std::filesystem::path file_;
  int line_;
  std::string field_;
  std::string message_;
};

/// \brief The largest data file (scene, problem, roadmap, plan, grasps) read [bytes].
inline constexpr std::uintmax_t kMaxInputFileBytes = 256u << 20;

/// \brief Throws a SceneError naming `file` unless it is a regular file (a folder is named as
///        one) of at most `max_bytes`.
void requireInputFile(const std::filesystem::path& file, std::uintmax_t max_bytes = kMaxInputFileBytes);

}  // namespace tangle::scene
