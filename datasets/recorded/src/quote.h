#pragma once
// Quoting of file content inside error messages (internal to leash_recorded).

#include <cstddef>
#include <cstdio>
#include <string>

namespace leash::recorded::internal {

/// `text` as it may appear in an error message: printable ASCII and tabs unchanged, every other byte
/// as \xNN, cut after `max_chars` characters with "..." appended, so that a binary or huge input
/// cannot flood (or drive) the user's terminal.
inline std::string quoteForMessage(const std::string& text, std::size_t max_chars = 80) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (out.size() >= max_chars) return out + "...";
    const auto c = static_cast<unsigned char>(text[i]);
    if ((c >= 0x20 && c < 0x7f) || c == '\t') {
      out += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  return out;
}

}  // namespace leash::recorded::internal
