#pragma once
// Checks a TOML document's bytes before the parser sees them.
//
// toml_text_problem: TOML must be valid UTF-8 without control characters other than tab, line
// feed and carriage return. Refusing anything else here also keeps such bytes away from toml11
// 3.7.1 (Debian 12), whose literal-string parser reads past the end of its buffer on an
// unterminated string holding invalid UTF-8 (found by fuzz/fuzz_scene; the input is in
// tests/fuzz-regressions/).
//
// toml_structure_problem: bounds what toml11 would otherwise spend without limit. Its parser
// recurses once per nested array or inline table (ten thousand levels overflow the stack), and
// rereads a value's whole line for each key and value on it (a 256 kB line of one-character
// values took it 14 s); every key, value and table costs it a few microseconds and a few
// hundred bytes. A small lexer (strings, literal strings, multi-line strings with their quotes
// and escapes, comments, keys, table headers, arrays, inline tables) counts these in one pass
// and refuses the first limit passed, naming it and where it was passed.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace drumdem {

// What toml11 3.7.1 costs, measured (g++ -O2; under AddressSanitizer at -O1, as fuzzed, 10 to 20
// times more): 0.1 us for a byte of anything; 5 us for a key part (it formats two error messages,
// each holding the line, before it reads a bare key); 1.5 us and 250 bytes for a value; 10 to
// 17 us and up to 1 kB for a table header, an inline table or a table a dotted key implies.
// Within these limits the costliest document accepted, whatever its shape, takes about 12 s and
// 1.1 GB, against 8 s and 420 MB for the 10^5-grain list below, on the machine these were measured
// on; the inputs the fuzzer builds (scripts/fuzz.sh: up to 32 kB) take at most about 1 s under ASan.
struct TomlLimits {
  std::size_t max_bytes;                      // the whole document
  std::size_t max_depth = 16;                 // arrays and inline tables nested; in one, a.b = [] nests 2
  std::size_t max_tables = 200'000;           // table headers, [x] and [[x]]
  std::size_t max_keys = 1'000'000;           // key = value pairs, inline tables' included
  std::size_t max_array_elements = 200'000;   // values in arrays, all arrays together
  std::size_t max_key_parts = 32;             // parts of one dotted key, a.b.c (headers' too)
  std::size_t max_all_key_parts = 1'500'000;  // key parts in the file: a.b.c = 1 counts 3
  std::size_t max_key_length = 256;           // bytes of one key or key part, quotes excluded
  // toml11 rereads a key's or a value's whole line: over the lines longer than long_line bytes,
  // the sum of (keys and values on the line, less the two of a key = value line, with the
  // closing bracket of an array or inline table counted as one) x (its length) is bounded by
  // max_rereading. One long string is linear; many values on one long line are quadratic.
  std::size_t long_line = 1000;
  std::size_t max_rereading = 10'000'000;
  // Appended to the messages of the limits a long list of tables meets first (size, tables,
  // keys, key parts, array elements): what the user can do instead.
  std::string_view bulk_hint = "";
};

// Scenes: an explicit [[grains]] list of 10^5 grains (one table of 8 keys each, every digit
// written: 22 MB, 100 000 tables, 800 000 keys, 900 000 key parts) loads in about 8 s; lists of
// more than 125 000 grains (8 keys each) to 200 000 (4 keys) meet the key or table limit.
inline constexpr TomlLimits scene_toml_limits{
    .max_bytes = 32u << 20, .bulk_hint = "; explicit [[grains]] lists longer than about 10^5 grains are not supported"};
// Studies are a few kilobytes: a base scene, a sweep, tolerances.
inline constexpr TomlLimits study_toml_limits{.max_bytes = 1u << 20};

// "line L, column C: <what is wrong>", or nothing when the text is acceptable.
std::optional<std::string> toml_text_problem(std::string_view text);

// "line L, column C: <what> (limit: N ...)", or nothing when the text stays within the limits.
// value_only: the text is one value (a --set override), not a document.
std::optional<std::string> toml_structure_problem(std::string_view text, const TomlLimits& limits,
                                                  bool value_only = false);

// The size, then the bytes, then the structure: what parse_toml checks before toml11 runs.
std::optional<std::string> toml_document_problem(std::string_view text, const TomlLimits& limits);

// The file's first max_bytes + 1 bytes (enough for the size check to refuse a larger one, without
// reading all of /dev/zero or a 10 GB file); nothing when the file cannot be opened.
std::optional<std::string> read_toml_file(const std::filesystem::path& file, std::size_t max_bytes);

}  // namespace drumdem
