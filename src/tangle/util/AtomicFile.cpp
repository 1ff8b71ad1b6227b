#include "tangle/util/AtomicFile.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

namespace tangle::util {
namespace {

// Removes the temporary file unless the write got as far as the rename.
struct TempFile {
  std::string path;
  int fd = -1;
  bool renamed = false;
  ~TempFile() {
    if (fd >= 0) ::close(fd);
    if (!renamed && !path.empty()) ::unlink(path.c_str());
  }
};

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& what, int error) {
  throw std::runtime_error("cannot write " + file.string() + ": " + what +
                           (error != 0 ? std::string(" (") + std::strerror(error) + ")" : ""));
}

// mkostemps' name: the target's, six letters or digits, ".tmp".
bool isTempNameOf(const std::string& name, const std::string& target) {
  if (name.size() != target.size() + 11 || name.compare(0, target.size(), target) != 0) return false;
  if (name[target.size()] != '.' || name.compare(name.size() - 4, 4, ".tmp") != 0) return false;
  for (std::size_t i = target.size() + 1; i < target.size() + 7; ++i)
    if (!std::isalnum(static_cast<unsigned char>(name[i]))) return false;
  return true;
}

// The temporary files of earlier writes of `file` that were killed before their rename (kill -9
// or a power cut leave them): removed once they are older than any write in progress can be.
void removeStaleTempFiles(const std::filesystem::path& file) {
  constexpr auto kStale = std::chrono::minutes(2);
  std::error_code ec;
  const auto folder = std::filesystem::absolute(file, ec).parent_path();
  const std::string target = file.filename().string();
  const auto now = std::filesystem::file_time_type::clock::now();
  for (std::filesystem::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (!isTempNameOf(name, target) || !it->is_regular_file(ec) || it->is_symlink(ec)) continue;
    const auto when = it->last_write_time(ec);
    if (!ec && now - when > kStale) ::unlink(it->path().c_str());
  }
}

}  // namespace

void writeFileAtomically(const std::filesystem::path& file, std::string_view text) {
  if (file.empty()) throw std::runtime_error("cannot write a file with an empty name");
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) fail(file, "it is a folder", 0);
  // A fresh name beside the target, created exclusively: mkostemps opens with O_CREAT|O_EXCL,
  // so a symlink or file planted at a guessable name is never followed or reused.
  TempFile tmp;
  tmp.path = file.string() + ".XXXXXX.tmp";
  tmp.fd = ::mkostemps(tmp.path.data(), 4, O_CLOEXEC);
  if (tmp.fd < 0) {
    const int e = errno;
    tmp.path.clear();
    fail(file, "cannot create a temporary file beside it", e);
  }
  // mkostemps makes the file 0600; our files are readable by all, as before (umask(2) cannot be
  // read without changing it, which would race with other threads creating files).
  if (::fchmod(tmp.fd, 0644) != 0) fail(file, "chmod of the temporary file failed", errno);
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(tmp.fd, text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail(file, "write failed", n < 0 ? errno : 0);
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(tmp.fd) != 0) fail(file, "fsync failed", errno);
  const int fd = tmp.fd;
  tmp.fd = -1;
  if (::close(fd) != 0) fail(file, "close failed", errno);
  if (std::rename(tmp.path.c_str(), file.c_str()) != 0) fail(file, "rename failed", errno);
  tmp.renamed = true;
  removeStaleTempFiles(file);
  // The rename itself is durable once the folder is synced.
  const auto parent = std::filesystem::absolute(file).parent_path();
  const int dir = ::open(parent.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

}  // namespace tangle::util
