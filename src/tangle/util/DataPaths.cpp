#include "tangle/util/DataPaths.h"

#include <dlfcn.h>

#include <cstdlib>
#include <stdexcept>
#include <string>
#include <system_error>

namespace tangle::util {
namespace {

bool holdsData(const std::filesystem::path& dir) {
  std::error_code ec;
  return std::filesystem::is_directory(dir / "problems", ec) || std::filesystem::is_directory(dir / "robots", ec);
}

void appendPathList(const char* value, std::vector<std::filesystem::path>& out) {
  if (value == nullptr) return;
  const std::string list(value);
  std::size_t begin = 0;
  while (begin <= list.size()) {
    const std::size_t end = std::min(list.find(':', begin), list.size());
    if (end > begin) out.emplace_back(list.substr(begin, end - begin));
    begin = end + 1;
  }
}

}  // namespace

std::filesystem::path dataDirectory() {
  if (const char* env = std::getenv("TANGLE_DATA_DIR"); env != nullptr && *env != '\0')
    return std::filesystem::path(env);
  // An installed program (<prefix>/bin/tangle) or module (<prefix>/lib/python3/dist-packages/
  // tangle/_tangle.so: this code's own file) finds <prefix>/share/tangle above it, wherever the
  // prefix was moved to.
  std::error_code ec;
  std::vector<std::filesystem::path> binaries;
  if (const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec); !ec) binaries.push_back(exe);
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&dataDirectory), &info) != 0 && info.dli_fname != nullptr)
    binaries.push_back(std::filesystem::absolute(info.dli_fname, ec));
  for (const auto& binary : binaries) {
    auto dir = binary.parent_path();
    for (int up = 0; up < 6 && !dir.empty() && dir != dir.root_path(); ++up, dir = dir.parent_path())
      if (holdsData(dir.parent_path() / "share/tangle")) return dir.parent_path() / "share/tangle";
  }
  // A program linking an installed library: the data installed with it.
  if (holdsData(TANGLE_INSTALL_DATA_DIR)) return std::filesystem::path(TANGLE_INSTALL_DATA_DIR);
  return std::filesystem::path(TANGLE_DEFAULT_DATA_DIR);
}

std::vector<std::filesystem::path> packageSearchPath() {
  std::vector<std::filesystem::path> out;
  appendPathList(std::getenv("TANGLE_PACKAGE_PATH"), out);
  appendPathList(std::getenv("ROS_PACKAGE_PATH"), out);
  out.push_back(dataDirectory());
  return out;
}

std::filesystem::path resolvePackageUri(const std::string& uri, const std::vector<std::filesystem::path>& search) {
  constexpr std::string_view scheme = "package://";
  if (uri.rfind(scheme, 0) != 0) return {};
  const std::string rest = uri.substr(scheme.size());
  const auto slash = rest.find('/');
  if (slash == std::string::npos || slash == 0) return {};
  const std::string package = rest.substr(0, slash), inside = rest.substr(slash + 1);
  if (package == "." || package == ".." || inside.empty()) return {};
  // Confined to its package: no absolute path, no step up out of it.
  const std::filesystem::path relative(inside);
  bool leaves = relative.is_absolute() || relative.has_root_path();
  for (const auto& part : relative) leaves = leaves || part == "..";
  if (leaves) throw std::invalid_argument(uri + ": a package:// path may not leave its package ('..' or '/')");
  std::error_code ec;
  for (const auto& dir : search) {
    for (const auto& root : {dir / package, dir}) {
      if (root == dir && dir.filename() != package) continue;
      const auto file = root / inside;
      if (std::filesystem::is_regular_file(file, ec)) return file;
    }
  }
  return {};
}

}  // namespace tangle::util
