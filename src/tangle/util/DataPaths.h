#pragma once
/// \file
/// \brief Where tangle's data (bundled problems, robots, the viewer's page) is found at run
///        time, without the source tree: $TANGLE_DATA_DIR, else `share/tangle` beside the
///        running program's prefix (`<prefix>/bin/tangle`), else the install prefix's
///        `share/tangle` when installed there, else the source tree the library was built from.

#include <filesystem>
#include <vector>

namespace tangle::util {

/// \brief The data folder (holds `problems/`, `robots/`, `web/dist/`). Never empty: the
///        last candidate is returned even when it does not exist, so errors can name it.
std::filesystem::path dataDirectory();

/// \brief The folders `package://NAME/...` URIs resolve against, in order: the entries of
///        $TANGLE_PACKAGE_PATH (colon-separated; ROS_PACKAGE_PATH too), then the data folder.
std::vector<std::filesystem::path> packageSearchPath();

/// \brief Resolves a `package://NAME/rest` URI against `search` (each folder may hold NAME,
///        or be NAME itself). Empty when no folder holds it; std::invalid_argument when the
///        rest leaves the package (a `..` step or an absolute path).
std::filesystem::path resolvePackageUri(const std::string& uri, const std::vector<std::filesystem::path>& search);

}  // namespace tangle::util
