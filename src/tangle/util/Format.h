#pragma once
/// \file
/// \brief printf-style formatting into a std::string (messages for people: reasons, progress).

#include <cstdio>
#include <string>

namespace tangle::util {

/// \brief `fmt` with `args` as std::snprintf formats them, cut at 511 characters.
template <class... Args>
std::string format(const char* fmt, Args... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

}  // namespace tangle::util
