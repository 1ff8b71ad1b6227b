#include "tangle/scene/SceneError.h"

#include "tangle/util/Text.h"

namespace tangle::scene {
namespace {
std::string compose(const std::filesystem::path& file, int line, const std::string& field, const std::string& message) {
  std::string text = util::printableLine(file.string(), 300);
  if (line > 0) text += ":" + std::to_string(line);
  text += ": ";
  if (!field.empty()) text += util::printableLine(field, 200) + ": ";
  return text + util::printableLine(message);
}
}  // namespace

SceneError::SceneError(const std::filesystem::path& file, int line, const std::string& field,
                       const std::string& message)
    : std::runtime_error(compose(file, line, field, message)),
      file_(file),
      line_(line),
      field_(field),
      message_(message) {}

void requireInputFile(const std::filesystem::path& file, std::uintmax_t max_bytes) {
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (ec || !std::filesystem::exists(status)) throw SceneError(file, 0, "", "file not found");
  if (std::filesystem::is_directory(status)) throw SceneError(file, 0, "", "is a folder, not a file");
  if (!std::filesystem::is_regular_file(status)) throw SceneError(file, 0, "", "is not a regular file");
  const auto size = std::filesystem::file_size(file, ec);
  if (ec) throw SceneError(file, 0, "", "cannot be read");
  if (size > max_bytes)
    throw SceneError(file, 0, "",
                     "is " + std::to_string((size + (1u << 20) - 1) >> 20) + " MiB, more than the " +
                         std::to_string(max_bytes >> 20) + " MiB a file may have here");
}

}  // namespace tangle::scene
