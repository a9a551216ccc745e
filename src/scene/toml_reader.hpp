#pragma once
// What the scene and study parsers share to read TOML: the parse of a document (the byte check of
// toml_text.hpp first, then toml11, each failure one message), and TableReader, which reads one
// table with typed getters and range checks whose messages name the key, the value and the
// allowed range, each prefixed with "origin:LINE: ", and refuses the keys it was not asked for.
//
// Both are templates on the error they throw (SceneError, StudyError: each parser throws its
// own) and on the toml11 value type: toml::value for scenes; SortedTomlValue for studies, whose
// tables iterate their keys in sorted order whatever the file's layout.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <toml.hpp>

#include "core/exact_text.hpp"
#include "scene/toml_text.hpp"

namespace drumdem {

// A toml11 value whose tables are std::map: keys iterate in sorted order.
using SortedTomlValue = toml::basic_value<toml::discard_comments, std::map, std::vector>;

// toml11's name for a value's type: "integer", "floating", "string", "table", ...
std::string toml_type_name(toml::value_t type);
template <class Value>
std::string toml_type_name(const Value& v) {
  return toml_type_name(v.type());
}

// "origin:LINE: " for a value read from the document, "origin (with --set): " for one that came
// from a --set override (parsed under the name "--set"), "origin: " where there is no line.
std::string location_prefix(const toml::source_location& location, const std::string& origin);

// Levenshtein distance, for naming the key a missing one was probably misspelt as.
std::size_t edit_distance(std::string_view a, std::string_view b);

namespace detail {
template <class Comment, template <class...> class Table, template <class...> class Array>
void parse_toml_stream(toml::basic_value<Comment, Table, Array>& root, std::istream& in, const std::string& origin) {
  root = toml::parse<Comment, Table, Array>(in, origin);
}
}  // namespace detail

// Parses a whole document named origin. Throws Error with "origin: line L, column C: ..." for
// bytes TOML refuses or a limit passed (both checked before toml11 sees the text: toml_text.hpp),
// "TOML syntax error in ..." with toml11's own message, or "cannot read origin: ...".
template <class Error, class Value = toml::value>
Value parse_toml(const std::string& text, const std::string& origin, const TomlLimits& limits) {
  if (const auto problem = toml_document_problem(text, limits)) throw Error(origin + ": " + *problem);
  Value root;
  try {
    std::istringstream in(text);
    detail::parse_toml_stream(root, in, origin);
  } catch (const toml::syntax_error& e) {
    throw Error(std::string("TOML syntax error in ") + e.what());
  } catch (const std::exception& e) {
    throw Error("cannot read " + origin + ": " + e.what());
  }
  return root;
}

// Reads one table (section "" for the document's top level), remembering which keys were asked
// for so that refuse_unknown_keys() can name any other. The table must outlive the reader.
template <class Error, class Value = toml::value>
class TableReader {
 public:
  TableReader(const Value& table, std::string section, std::string origin)
      : table_(table), section_(std::move(section)), origin_(std::move(origin)) {}

  const std::string& origin() const { return origin_; }
  std::string name(const std::string& key) const { return section_.empty() ? key : section_ + "." + key; }
  std::string where(const Value& v) const { return location_prefix(v.location(), origin_); }

  // Whether the key is present; either way it becomes a known key.
  bool has(const std::string& key) {
    known_.insert(key);
    return table_.as_table().count(key) != 0;
  }

  const Value& raw(const std::string& key) {
    known_.insert(key);
    return table_.as_table().at(key);
  }

  // A sub-table: nullptr when absent (and then not a known key), refused when not a table.
  const Value* section(const std::string& key) {
    const auto& t = table_.as_table();
    const auto it = t.find(key);
    if (it == t.end()) return nullptr;
    if (!it->second.is_table())
      throw Error(where(it->second) + "[" + name(key) + "] must be a table, got " + toml_type_name(it->second));
    known_.insert(key);
    return &it->second;
  }

  // "where key = value ..." when the message starts with '=', "where key: message" otherwise;
  // a missing key is placed at its table and gets a typo hint.
  [[noreturn]] void fail(const std::string& key, const std::string& message) {
    const bool present = has(key);
    const Value& v = present ? raw(key) : table_;
    const bool is_value = !message.empty() && message[0] == '=';
    throw Error(where(v) + name(key) + (is_value ? " " : ": ") + message + (present ? "" : typo_hint(key)));
  }

  // A missing key is often a misspelt one: name the table's key closest to it. (Keys whose
  // lengths differ by more than 2 are more than 2 edits apart: skipping them keeps a table of a
  // million keys from costing seconds of edit distances.)
  std::string typo_hint(const std::string& key) const {
    for (const auto& [present, value] : table_.as_table())
      if (present.size() <= key.size() + 2 && key.size() <= present.size() + 2 && present != key &&
          !known_.count(present) && edit_distance(present, key) <= 2)
        return "; this table has '" + present + "', which is not a known key: a typo of '" + key + "'?";
    return "";
  }

  double number(const std::string& key) {
    if (!has(key)) fail(key, "missing required key (a number)");
    const auto& v = raw(key);
    double out;
    if (v.is_integer())
      out = static_cast<double>(v.as_integer());
    else if (v.is_floating())
      out = v.as_floating();
    else
      throw Error(where(v) + name(key) + ": expected a number, got " + toml_type_name(v));
    if (!std::isfinite(out)) throw Error(where(v) + name(key) + " = " + exact_text(out) + ": must be a finite number");
    return out;
  }

  double number_or(const std::string& key, double fallback) { return has(key) ? number(key) : fallback; }

  std::optional<double> optional_number(const std::string& key) {
    if (!has(key)) return std::nullopt;
    return number(key);
  }

  std::string string(const std::string& key, const std::string& fallback) {
    if (!has(key)) return fallback;
    const auto& v = raw(key);
    if (!v.is_string()) throw Error(where(v) + name(key) + ": expected a string, got " + toml_type_name(v));
    return v.as_string().str;
  }

  bool boolean(const std::string& key, bool fallback) {
    if (!has(key)) return fallback;
    const auto& v = raw(key);
    if (!v.is_boolean()) throw Error(where(v) + name(key) + ": expected true or false, got " + toml_type_name(v));
    return v.as_boolean();
  }

  std::int64_t integer(const std::string& key, std::int64_t fallback) {
    if (!has(key)) return fallback;
    const auto& v = raw(key);
    if (v.is_integer()) return v.as_integer();
    if (v.is_floating()) {
      const double d = v.as_floating();
      if (std::isfinite(d) && d == std::floor(d) && std::abs(d) < 9e15) return static_cast<std::int64_t>(d);
    }
    throw Error(where(v) + name(key) + ": expected an integer, got " + toml_type_name(v) +
                (v.is_floating() ? " " + exact_text(v.as_floating()) : ""));
  }

  // Range checks: each message names the key, the value and the allowed range.
  double positive(const std::string& key) {
    const double v = number(key);
    if (!(v > 0)) fail(key, "= " + exact_text(v) + " is out of range; allowed: > 0");
    return v;
  }
  double at_least(const std::string& key, double v, double low) {
    if (!(v >= low)) fail(key, "= " + exact_text(v) + " is out of range; allowed: >= " + exact_text(low));
    return v;
  }
  double within(const std::string& key, double v, double low, double high, bool low_open, bool high_open) {
    const bool ok = (low_open ? v > low : v >= low) && (high_open ? v < high : v <= high);
    if (!ok)
      fail(key, "= " + exact_text(v) + " is out of range; allowed: " + (low_open ? "(" : "[") + exact_text(low) + ", " +
                    exact_text(high) + (high_open ? ")" : "]"));
    return v;
  }

  // Refuses the first key (in the table's order) that was never asked for, listing the known ones.
  void refuse_unknown_keys() const {
    for (const auto& [key, value] : table_.as_table()) {
      if (known_.count(key)) continue;
      std::string allowed;
      for (const auto& k : known_) allowed += (allowed.empty() ? "" : ", ") + k;
      throw Error(where(value) + "unknown key '" + name(key) + "'" +
                  (allowed.empty() ? "" : "; known keys here: " + allowed));
    }
  }

 private:
  const Value& table_;
  std::string section_;
  std::string origin_;
  std::set<std::string> known_;
};

}  // namespace drumdem
