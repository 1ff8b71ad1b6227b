#include "tangle/util/SettingsTable.h"

#include <cerrno>
#include <cstdlib>

namespace tangle::util {

std::pair<std::string, double> parseSettingAssignment(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw std::invalid_argument("expected NAME=VALUE, got '" + text + "'");
  const std::string name = text.substr(0, eq), number = text.substr(eq + 1);
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(number.c_str(), &end);
  if (end == number.c_str() || *end != '\0' || errno == ERANGE)
    throw std::invalid_argument("setting " + name + ": expected a number, got '" + number + "'");
  return {name, value};
}

}  // namespace tangle::util
