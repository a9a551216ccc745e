#include "scene/toml_text.hpp"

#include <cstdio>

namespace drumdem {

std::optional<std::string> toml_text_problem(std::string_view text) {
  std::size_t line = 1, column = 1;
  auto problem = [&](const std::string& what) {
    return "line " + std::to_string(line) + ", column " + std::to_string(column) + ": " + what;
  };
  auto hex = [](unsigned char c) {
    char buffer[8];
    std::snprintf(buffer, sizeof buffer, "0x%02X", c);
    return std::string(buffer);
  };
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x80) {
      if (c == '\n') {
        ++line;
        column = 1;
        ++i;
        continue;
      }
      if ((c < 0x20 && c != '\t' && c != '\r') || c == 0x7F)
        return problem("control character " + hex(c) + " (TOML allows only tab, line feed and carriage return)");
      ++i, ++column;
      continue;
    }
    // A multi-byte UTF-8 sequence: lead byte, then continuation bytes 10xxxxxx; no overlong
    // forms, no surrogates, nothing above U+10FFFF.
    std::size_t length = 0;
    unsigned code = 0;
    if (c >= 0xC2 && c <= 0xDF)
      length = 2, code = c & 0x1Fu;
    else if (c >= 0xE0 && c <= 0xEF)
      length = 3, code = c & 0x0Fu;
    else if (c >= 0xF0 && c <= 0xF4)
      length = 4, code = c & 0x07u;
    else
      return problem("byte " + hex(c) + " is not valid UTF-8 (TOML files are UTF-8)");
    if (i + length > text.size()) return problem("truncated UTF-8 sequence (TOML files are UTF-8)");
    for (std::size_t k = 1; k < length; ++k) {
      const auto b = static_cast<unsigned char>(text[i + k]);
      if ((b & 0xC0u) != 0x80u)
        return problem("byte " + hex(c) + " begins a " + std::to_string(length) +
                       "-byte UTF-8 sequence but is followed by " + hex(b) +
                       " (TOML files are UTF-8; is this file Latin-1?)");
      code = (code << 6) | (b & 0x3Fu);
    }
    if ((length == 3 && code < 0x800) || (length == 4 && (code < 0x10000 || code > 0x10FFFF)) ||
        (code >= 0xD800 && code <= 0xDFFF))
      return problem("invalid UTF-8 sequence (TOML files are UTF-8)");
    i += length;
    ++column;
  }
  return std::nullopt;
}

}  // namespace drumdem
