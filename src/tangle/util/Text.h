#pragma once
/// \file
/// \brief Text from input made safe to print: one line, no terminal control, bounded length.

#include <cstddef>
#include <string>

namespace tangle::util {

/// \brief `text` as one printable line: control characters (newlines, tabs, ESC of an ANSI
///        sequence, DEL) written as `\n`, `\t`, `\x1b`...; longer than `max_chars`, cut there
///        and ended with "... (N more characters)". UTF-8 passes through.
[[nodiscard]] std::string printableLine(const std::string& text, std::size_t max_chars = 600);

}  // namespace tangle::util
