#pragma once
/// \file
/// \brief The one error type of bad scene, problem and data files.

#include <filesystem>
#include <stdexcept>
#include <string>

namespace tangle::scene {

/// \brief A file that cannot be used. The message names the file, the field and, where
///        known, the line: "problems/x.yaml:12: obstacles[0].shape.size: must be positive".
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

}  // namespace tangle::scene
