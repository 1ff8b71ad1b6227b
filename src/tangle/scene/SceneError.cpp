#include "tangle/scene/SceneError.h"

namespace tangle::scene {
namespace {
std::string compose(const std::filesystem::path& file, int line, const std::string& field, const std::string& message) {
  std::string text = file.string();
  if (line > 0) text += ":" + std::to_string(line);
  text += ": ";
  if (!field.empty()) text += field + ": ";
  return text + message;
}
}  // namespace

SceneError::SceneError(const std::filesystem::path& file, int line, const std::string& field,
                       const std::string& message)
    : std::runtime_error(compose(file, line, field, message)),
      file_(file),
      line_(line),
      field_(field),
      message_(message) {}

}  // namespace tangle::scene
