#pragma once
// Checks a TOML document's bytes before the parser sees them. TOML must be valid UTF-8 without
// control characters other than tab, line feed and carriage return. Refusing anything else here
// also keeps such bytes away from toml11 3.7.1 (Debian 12), whose literal-string parser reads
// past the end of its buffer on an unterminated string holding invalid UTF-8 (found by
// fuzz/fuzz_scene; the input is in tests/fuzz-regressions/).
#include <optional>
#include <string>
#include <string_view>

namespace drumdem {

// "line L, column C: <what is wrong>", or nothing when the text is acceptable.
std::optional<std::string> toml_text_problem(std::string_view text);

}  // namespace drumdem
