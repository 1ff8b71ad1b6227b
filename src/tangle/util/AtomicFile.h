#pragma once
/// \file
/// \brief Writing a file so that readers see the old content or the new, never a torn one.

#include <filesystem>
#include <string_view>

namespace tangle::util {

/// \brief Writes `text` to `file` through a temporary file beside it (a fresh name, created
///        with O_EXCL, so a planted symlink is never followed), fsync and rename. Throws
///        std::runtime_error naming the file when it cannot; `file` is then untouched and the
///        temporary file removed.
void writeFileAtomically(const std::filesystem::path& file, std::string_view text);

}  // namespace tangle::util
