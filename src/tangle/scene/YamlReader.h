#pragma once
/// \file
/// \brief Typed, located reading of YAML: every failure becomes a SceneError that names
///        the file, the dotted field path and the line.

#include <yaml-cpp/yaml.h>

#include <array>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "tangle/scene/SceneError.h"

namespace tangle::scene {

/// \brief The largest size and farthest position a scene may give [m]: a room is a few
///        metres, a factory hall a few hundred.
inline constexpr double kMaxLength = 1000.0;

/// \brief One node of a YAML document together with where it came from.
class YamlField {
 public:
  YamlField(YAML::Node node, std::string path, std::filesystem::path file, int parent_line = 0);

  /// \brief Parses a whole file; a missing file or a syntax error is a SceneError.
  static YamlField loadFile(const std::filesystem::path& file);

  /// \brief The required member `key` of this map.
  [[nodiscard]] YamlField at(const std::string& key) const;
  /// \brief The member `key` if present (and not null).
  [[nodiscard]] std::optional<YamlField> find(const std::string& key) const;
  /// \brief Rejects members other than `keys` (catches misspelt keys).
  void allowOnly(std::initializer_list<const char*> keys) const;
  /// \brief Fails unless the node is a map.
  void requireMap() const;

  [[nodiscard]] bool isMap() const { return node_.IsMap(); }
  [[nodiscard]] bool isScalar() const { return node_.IsScalar(); }
  [[nodiscard]] bool isSequence() const { return node_.IsSequence(); }

  [[nodiscard]] std::string string() const;
  [[nodiscard]] double number() const;    ///< finite
  [[nodiscard]] double positive() const;  ///< finite and > 0
  /// \brief A size of a thing in a scene [m]: positive and at most kMaxLength (collision
  ///        checks lose all precision on bodies of 1e150 m and call every pose free).
  [[nodiscard]] double length() const;
  /// \brief Three sizes, each as length().
  [[nodiscard]] std::array<double, 3> lengthVec3() const;
  [[nodiscard]] double nonNegative() const;  ///< finite and >= 0
  [[nodiscard]] int integer() const;
  [[nodiscard]] bool boolean() const;
  [[nodiscard]] std::vector<double> numbers(std::size_t count) const;  ///< a sequence of `count` finite numbers
  [[nodiscard]] std::array<double, 2> vec2() const;
  [[nodiscard]] std::array<double, 3> vec3() const;
  [[nodiscard]] std::array<double, 3> positiveVec3() const;
  /// \brief A quaternion w, x, y, z of norm 1 (within 1e-3), returned normalised.
  [[nodiscard]] std::array<double, 4> unitQuaternion() const;
  [[nodiscard]] std::vector<YamlField> sequence() const;
  [[nodiscard]] std::vector<std::pair<std::string, YamlField>> members() const;
  /// \brief A path relative to the file's folder, made absolute.
  [[nodiscard]] std::filesystem::path filePath() const;
  /// \brief Like filePath(), and the file must exist.
  [[nodiscard]] std::filesystem::path existingFile() const;

  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] const std::filesystem::path& file() const { return file_; }
  [[nodiscard]] int line() const;
  [[nodiscard]] const YAML::Node& node() const { return node_; }

  /// \brief Throws the SceneError for this field.
  [[noreturn]] void fail(const std::string& message) const;

 private:
  YAML::Node node_;
  std::string path_;
  std::filesystem::path file_;
  int parent_line_;
};

}  // namespace tangle::scene
