#include "scene/toml_text.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <vector>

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

namespace {

// A one-pass lexer that knows as much TOML as the limits need: where strings, comments, keys,
// table headers, values, arrays and inline tables begin and end. On text that is not TOML it
// carries on as best it can (toml11 will refuse the text anyway, at or before that point), never
// skipping a bracket toml11 could take for an array or an inline table.
class StructureScan {
 public:
  StructureScan(std::string_view text, const TomlLimits& limits, bool value_only)
      : t_(text), limits_(limits), expect_(value_only ? Expect::value : Expect::statement) {}

  std::optional<std::string> run() {
    while (i_ < t_.size() && !problem_) step();
    if (!problem_) end_line();
    return problem_;
  }

 private:
  // What the next token is: a statement (a key or a table header at the start of a line, outside
  // any array or inline table), a key (after a key part, or in an inline table), a value (after
  // '=', in an array), or what may follow a value (',', a closing bracket, a comment, a newline).
  enum class Expect { statement, key, value, after_value };

  std::string_view t_;
  const TomlLimits& limits_;
  Expect expect_;
  std::size_t i_ = 0;
  std::size_t line_ = 1, line_start_ = 0;
  std::string containers_;           // the open arrays '[' and inline tables '{', innermost last
  std::vector<std::size_t> levels_;  // the nesting level inside each, as toml11 recurses into it
  // In an inline table, a key a.b.c puts its value two levels further in: toml11 builds and
  // copies those tables at each level of its recursion, as it does arrays and inline tables.
  std::size_t key_levels_ = 0;
  std::size_t key_parts_ = 0, all_key_parts_ = 0, tables_ = 0, keys_ = 0, elements_ = 0;
  std::size_t tokens_on_line_ = 0, first_token_ = 0;
  unsigned long long rereading_ = 0;
  std::optional<std::string> problem_;

  // Columns count characters, as in toml_text_problem (the text is UTF-8 by now).
  std::size_t column(std::size_t at) const {
    std::size_t c = 1;
    for (std::size_t k = line_start_; k < at; ++k) c += (static_cast<unsigned char>(t_[k]) & 0xC0u) != 0x80u;
    return c;
  }
  void fail(std::size_t at, const std::string& what) {
    if (!problem_) problem_ = "line " + std::to_string(line_) + ", column " + std::to_string(column(at)) + ": " + what;
  }

  // A key part or a value that toml11 will reread its whole line for.
  void token(std::size_t at) {
    if (tokens_on_line_++ == 0) first_token_ = at;
  }
  void end_line() {
    const std::size_t length = i_ - line_start_;
    if (length > limits_.long_line && tokens_on_line_ > 2) {
      rereading_ += static_cast<unsigned long long>(tokens_on_line_ - 2) * length;
      if (rereading_ > limits_.max_rereading)
        fail(first_token_,
             "too many keys and values on long lines: toml11 rereads a line for each key and value on it, here "
             "more than " +
                 std::to_string(limits_.max_rereading) + " bytes in all over the lines longer than " +
                 std::to_string(limits_.long_line) + " bytes (limit: " + std::to_string(limits_.max_rereading) +
                 "; break long arrays over several lines, write long inline tables as [tables])");
    }
    tokens_on_line_ = 0;
  }
  void newline() {  // t_[i_] is '\n'
    end_line();
    ++i_;
    ++line_;
    line_start_ = i_;
  }

  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r'; }
  // Ends a bare key or a bare value (number, boolean, date); '.' ends only a key part.
  static bool ends_bare(char c, bool in_key) {
    switch (c) {
      case ' ':
      case '\t':
      case '\r':
      case '\n':
      case '#':
      case '"':
      case '\'':
      case '[':
      case ']':
      case '{':
      case '}':
      case ',':
      case '=':
        return true;
      case '.':
        return in_key;
      default:
        return false;
    }
  }

  // Skips a string starting at i_ (its quote), multi-line or not; returns the length of what is
  // between the quotes. An unterminated one-line string ends at the end of its line.
  std::size_t skip_string() {
    const char quote = t_[i_];
    const bool basic = quote == '"';
    if (i_ + 2 < t_.size() && t_[i_ + 1] == quote && t_[i_ + 2] == quote) {
      i_ += 3;
      const std::size_t start = i_;
      while (i_ < t_.size()) {
        const char c = t_[i_];
        if (c == '\n') {
          newline();
        } else if (basic && c == '\\') {
          ++i_;  // the escaped character, unless it is the line end of a line-ending backslash
          if (i_ < t_.size() && t_[i_] != '\n') ++i_;
        } else if (c == quote) {
          std::size_t run = 0;
          while (i_ + run < t_.size() && t_[i_ + run] == quote) ++run;
          i_ += run;
          if (run >= 3) return i_ - run - start;  // up to two quotes may precede the closing three
        } else {
          ++i_;
        }
      }
      return i_ - start;
    }
    const std::size_t start = ++i_;
    while (i_ < t_.size() && t_[i_] != '\n') {
      const char c = t_[i_];
      if (c == quote) return ++i_ - 1 - start;
      if (basic && c == '\\' && i_ + 1 < t_.size() && t_[i_ + 1] != '\n') ++i_;
      ++i_;
    }
    return i_ - start;
  }

  void key_part(std::size_t at, std::size_t length) {
    token(at);
    if (++key_parts_ > limits_.max_key_parts)
      fail(at, "a dotted key with more than " + std::to_string(limits_.max_key_parts) +
                   " parts (limit: " + std::to_string(limits_.max_key_parts) + " parts)");
    else if (++all_key_parts_ > limits_.max_all_key_parts)
      fail(at, "more than " + std::to_string(limits_.max_all_key_parts) +
                   " key parts in the file, a dotted key counting each part (limit: " +
                   std::to_string(limits_.max_all_key_parts) + std::string(limits_.bulk_hint) + ")");
    else if (length > limits_.max_key_length)
      fail(at, "a key of " + std::to_string(length) + " bytes (limit: " + std::to_string(limits_.max_key_length) +
                   " bytes)");
  }

  void value(std::size_t at) {
    token(at);
    key_levels_ = 0;
    if (!containers_.empty() && containers_.back() == '[' && ++elements_ > limits_.max_array_elements)
      fail(at, "more than " + std::to_string(limits_.max_array_elements) + " array elements in the file (limit: " +
                   std::to_string(limits_.max_array_elements) + std::string(limits_.bulk_hint) + ")");
  }

  void open(char bracket, std::size_t key_levels) {
    const std::size_t level = (levels_.empty() ? 0 : levels_.back()) + 1 + key_levels;
    if (level > limits_.max_depth) {
      fail(i_, "arrays and inline tables nested more than " + std::to_string(limits_.max_depth) +
                   " deep (limit: " + std::to_string(limits_.max_depth) +
                   " levels, each part of a dotted key inside an inline table counting one)");
      return;
    }
    containers_ += bracket;
    levels_.push_back(level);
    ++i_;
    expect_ = bracket == '[' ? Expect::value : Expect::key;
    key_parts_ = 0;
  }

  void close(char bracket) {
    ++i_;
    if (containers_.empty() || containers_.back() != (bracket == ']' ? '[' : '{')) return;  // toml11 refuses it
    containers_.pop_back();
    levels_.pop_back();
    token(i_ - 1);  // the end of a value that may have begun on another line
    expect_ = Expect::after_value;
  }

  // A table header [a.b] or [[a.b]] at the start of a line, outside any array or inline table.
  void header() {
    const std::size_t at = i_;
    const bool array_of_tables = i_ + 1 < t_.size() && t_[i_ + 1] == '[';
    i_ += array_of_tables ? 2 : 1;
    if (++tables_ > limits_.max_tables) {
      fail(at, "more than " + std::to_string(limits_.max_tables) + " table headers (limit: " +
                   std::to_string(limits_.max_tables) + " tables" + std::string(limits_.bulk_hint) + ")");
      return;
    }
    key_parts_ = 0;
    while (i_ < t_.size() && !problem_) {
      const char c = t_[i_];
      if (is_space(c) || c == '.') {
        ++i_;
      } else if (c == '"' || c == '\'') {
        const std::size_t part = i_;
        key_part(part, skip_string());
      } else if (c == ']') {
        i_ += array_of_tables && i_ + 1 < t_.size() && t_[i_ + 1] == ']' ? 2 : 1;
        break;
      } else if (!ends_bare(c, true)) {
        const std::size_t part = i_;
        while (i_ < t_.size() && !ends_bare(t_[i_], true)) ++i_;
        key_part(part, i_ - part);
      } else {
        break;  // not a header toml11 accepts: let the main loop go on from here
      }
    }
    key_parts_ = 0;
    expect_ = Expect::after_value;
  }

  void step() {
    const char c = t_[i_];
    if (c == '\n') {
      newline();
      if (containers_.empty()) {
        expect_ = Expect::statement;
        key_parts_ = 0;
      }
      return;
    }
    if (is_space(c)) {
      ++i_;
      return;
    }
    if (c == '#') {
      const std::size_t end = t_.find('\n', i_);
      i_ = end == std::string_view::npos ? t_.size() : end;
      return;
    }
    const std::size_t at = i_;
    switch (c) {
      case '"':
      case '\'': {
        if (expect_ == Expect::statement || expect_ == Expect::key) {
          expect_ = Expect::key;
          key_part(at, skip_string());
        } else {
          value(at);
          const std::size_t line = line_;
          skip_string();
          if (line_ != line) token(i_ - 1);  // a multi-line string: toml11 rereads its last line too
          expect_ = Expect::after_value;
        }
        return;
      }
      case '[':
        if (expect_ == Expect::statement) return header();
        [[fallthrough]];
      case '{': {
        const std::size_t key_levels = key_levels_;
        value(at);
        return open(c, key_levels);
      }
      case ']':
      case '}':
        return close(c);
      case ',':
        ++i_;
        if (!containers_.empty()) expect_ = containers_.back() == '[' ? Expect::value : Expect::key;
        key_parts_ = 0;
        key_levels_ = 0;
        return;
      case '=':
        ++i_;
        if (expect_ == Expect::key && ++keys_ > limits_.max_keys)
          fail(at, "more than " + std::to_string(limits_.max_keys) + " keys (limit: " +
                       std::to_string(limits_.max_keys) + " keys" + std::string(limits_.bulk_hint) + ")");
        key_levels_ = !containers_.empty() && containers_.back() == '{' && key_parts_ > 1 ? key_parts_ - 1 : 0;
        key_parts_ = 0;
        expect_ = Expect::value;
        return;
      case '.':
        if (expect_ == Expect::statement || expect_ == Expect::key) {
          ++i_;
          return;
        }
        break;
      default:
        break;
    }
    // A bare key part, or a bare value (number, boolean, date and time), or its continuation
    // after a space (a date and a time).
    const bool in_key = expect_ == Expect::statement || expect_ == Expect::key;
    while (i_ < t_.size() && !ends_bare(t_[i_], in_key)) ++i_;
    if (i_ == at) ++i_;  // nothing bare here after all: step over the character
    if (in_key) {
      expect_ = Expect::key;
      key_part(at, i_ - at);
    } else if (expect_ == Expect::value) {
      value(at);
      expect_ = Expect::after_value;
    }
  }
};

}  // namespace

std::optional<std::string> toml_structure_problem(std::string_view text, const TomlLimits& limits, bool value_only) {
  return StructureScan(text, limits, value_only).run();
}

std::optional<std::string> toml_document_problem(std::string_view text, const TomlLimits& limits) {
  if (text.size() > limits.max_bytes) {
    const std::size_t at = limits.max_bytes;
    const std::string_view before = text.substr(0, at);
    const std::size_t line = 1 + static_cast<std::size_t>(std::count(before.begin(), before.end(), '\n'));
    const std::size_t line_start = before.rfind('\n') == std::string_view::npos ? 0 : before.rfind('\n') + 1;
    std::size_t column = 1;
    for (std::size_t k = line_start; k < at; ++k) column += (static_cast<unsigned char>(text[k]) & 0xC0u) != 0x80u;
    return "line " + std::to_string(line) + ", column " + std::to_string(column) + ": the file is longer than " +
           std::to_string(limits.max_bytes) + " bytes (limit: " + std::to_string(limits.max_bytes) + " bytes" +
           std::string(limits.bulk_hint) + ")";
  }
  if (auto problem = toml_text_problem(text)) return problem;
  return toml_structure_problem(text, limits);
}

std::optional<std::string> read_toml_file(const std::filesystem::path& file, std::size_t max_bytes) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  std::string text;
  std::vector<char> buffer(1 << 16);
  while (text.size() <= max_bytes && in) {
    const std::size_t want = std::min(buffer.size(), max_bytes + 1 - text.size());
    in.read(buffer.data(), static_cast<std::streamsize>(want));
    text.append(buffer.data(), static_cast<std::size_t>(in.gcount()));
  }
  return text;
}

}  // namespace drumdem
