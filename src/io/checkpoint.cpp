#include "io/checkpoint.hpp"

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>

#include <nlohmann/json.hpp>

#include "core/grain_order.hpp"
#include "io/atomic_file.hpp"

namespace drumdem {

namespace {
constexpr std::string_view magic_prefix = "drumdem-checkpoint ";
constexpr int current_version = 4;

std::uint64_t fnv1a(std::string_view bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

[[maybe_unused]] std::uint64_t byteswap(std::uint64_t v) {  // used on big-endian machines only
  std::uint64_t out = 0;
  for (int k = 0; k < 8; ++k) out |= ((v >> (8 * k)) & 0xFFu) << (8 * (7 - k));
  return out;
}

// The file holds every number little-endian, whatever machine wrote it; on a little-endian
// machine (every machine this runs on today) both directions are a plain copy.
void append_little_endian(std::string& out, std::uint64_t v) {
  if constexpr (std::endian::native == std::endian::big) v = byteswap(v);
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}
std::uint64_t read_little_endian(const char* p) {
  std::uint64_t v;
  std::memcpy(&v, p, sizeof v);
  if constexpr (std::endian::native == std::endian::big) v = byteswap(v);
  return v;
}
void append_doubles(std::string& out, const std::vector<double>& values, std::size_t n) {
  if (n == 0) return;
  if (values.size() != n) {  // a scheme that has not evaluated forces yet carries no acceleration
    out.append(n * sizeof(double), '\0');
  } else if constexpr (std::endian::native == std::endian::little) {
    out.append(reinterpret_cast<const char*>(values.data()), n * sizeof(double));
  } else {
    for (double v : values) append_little_endian(out, std::bit_cast<std::uint64_t>(v));
  }
}
void read_doubles(const char* p, std::vector<double>& values) {
  if (values.empty()) return;  // memcpy is not given the null data() of an empty vector
  if constexpr (std::endian::native == std::endian::little) {
    std::memcpy(values.data(), p, values.size() * sizeof(double));
  } else {
    for (double& v : values) {
      v = std::bit_cast<double>(read_little_endian(p));
      p += sizeof(double);
    }
  }
}

// The per-grain arrays in file order, with the names version 2 records them under; G and A are
// Grains and Accelerations, const or not. A new kind of state is a new named section and a new
// version number (version 3 added the contact history after these); a reader refuses a section
// it does not know.
template <class G, class A, class F>
void for_each_array(G& g, A& a, F&& f) {
  f("x", g.x);
  f("y", g.y);
  f("vx", g.vx);
  f("vy", g.vy);
  f("omega", g.omega);
  f("radius", g.radius);
  f("mass", g.mass);
  f("inertia", g.inertia);
  f("inverse_mass", g.inverse_mass);
  f("inverse_inertia", g.inverse_inertia);
  f("ax", a.ax);
  f("ay", a.ay);
  f("alpha", a.alpha);
}
constexpr std::size_t arrays = 13;

// The bytes after the header: the per-grain arrays, then (version 3) the contact history: the
// pairs' first and second grains (unsigned 64-bit), their state (fields per pair) and each
// grain's wall state (fields per grain, or none), then (version 4) each grain's id (unsigned
// 64-bit), the grains being in the order the run kept them in memory.
std::size_t payload_bytes(int version, std::size_t grains, std::size_t fields, std::size_t pairs, std::size_t walls) {
  return arrays * grains * sizeof(double) + 2 * pairs * sizeof(std::uint64_t) +
         (pairs + walls) * fields * sizeof(double) + (version >= 4 ? grains * sizeof(std::uint64_t) : 0);
}

nlohmann::json section_names() {
  nlohmann::json names = nlohmann::json::array();
  Grains g;
  Accelerations a;
  for_each_array(g, a, [&](const char* name, const std::vector<double>&) { names.push_back(name); });
  return names;
}
}  // namespace

std::filesystem::path checkpoint_path(const std::filesystem::path& run_directory) {
  return run_directory / "checkpoint.bin";
}

std::string checkpoint_bytes(const Checkpoint& c) {
  const std::size_t n = c.grains.size();
  nlohmann::json header = {
      {"scene_toml", c.scene_toml},
      {"overrides", c.overrides},
      {"scene_origin", c.scene_origin},
      {"scheme", c.scheme},
      {"step", c.step},
      {"time", c.time},
      {"frames_written", c.frames_written},
      {"force_evaluations", c.force_evaluations},
      {"wall_seconds", c.wall_seconds},
      {"energy_bound", c.energy_bound},
      {"byte_order", "little-endian"},
      {"arrays", section_names()},
      {"grains", n},
      {"contact_fields", c.history.fields},
      {"contact_pairs", c.history.pairs()},
      {"wall_contacts", c.history.fields.empty() ? 0 : c.history.wall_values.size() / c.history.fields.size()},
      {"bytes", payload_bytes(current_version, n, c.history.fields.size(), c.history.pairs(),
                              c.history.fields.empty() ? 0 : c.history.wall_values.size() / c.history.fields.size())}};
  header["largest_overlap"] = {{"fraction", c.largest_overlap.fraction},
                               {"grain", c.largest_overlap.grain},
                               {"partner", c.largest_overlap.partner},
                               {"time", c.largest_overlap.time}};
  if (c.settling_pending) header["settling_pending"] = true;  // absent from every other checkpoint
  std::string out(magic_prefix);
  out += std::to_string(current_version) + "\n";
  out += header.dump();
  out += '\n';
  for_each_array(c.grains, c.carried, [&](const char*, const std::vector<double>& v) { append_doubles(out, v, n); });
  const ContactHistory& h = c.history;
  for (const std::int64_t i : h.first) append_little_endian(out, static_cast<std::uint64_t>(i));
  for (const std::int64_t j : h.second) append_little_endian(out, static_cast<std::uint64_t>(j));
  append_doubles(out, h.pair_values, h.pair_values.size());
  append_doubles(out, h.wall_values, h.wall_values.size());
  for (std::size_t i = 0; i < n; ++i)
    append_little_endian(out,
                         static_cast<std::uint64_t>(c.grains.id.size() == n ? c.grains.id[i] : static_cast<int>(i)));
  append_little_endian(out, fnv1a(out));
  return out;
}

void write_checkpoint(const std::filesystem::path& file, const Checkpoint& c) {
  write_file_atomically(file, checkpoint_bytes(c));
}

Checkpoint read_checkpoint(const std::filesystem::path& file) {
  auto bad = [&](const std::string& why) { return CheckpointError("checkpoint " + file.string() + " " + why); };
  std::error_code ec;
  if (!std::filesystem::exists(file, ec))
    throw CheckpointError("no checkpoint at " + file.string() + " (was the run started by this version of drumdem?)");
  if (!std::filesystem::is_regular_file(file, ec)) throw bad("is not a regular file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw CheckpointError("cannot open the checkpoint " + file.string());
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());

  if (bytes.compare(0, magic_prefix.size(), magic_prefix) != 0)
    throw bad("is not a drumdem checkpoint (no 'drumdem-checkpoint' line)");
  const std::size_t first_eol = bytes.find('\n');
  const std::string version_text = bytes.substr(magic_prefix.size(), first_eol - magic_prefix.size());
  int version = 0;
  if (version_text == "1")
    version = 1;
  else if (version_text == "2")
    version = 2;
  else if (version_text == "3")
    version = 3;
  else if (version_text == "4")
    version = 4;
  else
    throw bad("is format version '" + version_text.substr(0, 20) +
              "'; this drumdem reads versions 1 to 4 (written by " + "a newer drumdem? resume it with that one)");
  // Version 1 held its numbers in the byte order of the machine that wrote it: every machine
  // drumdem 1 ran on was little-endian, so it reads as version 2's little-endian layout.
  if (version == 1 && std::endian::native != std::endian::little)
    throw bad(
        "is format version 1, written in the byte order of a little-endian machine; this machine is big-endian: "
        "resume it on a little-endian machine");

  if (bytes.size() < first_eol + 1 + sizeof(std::uint64_t)) throw bad("is truncated");
  const std::uint64_t stored = read_little_endian(bytes.data() + bytes.size() - sizeof stored);
  if (fnv1a(std::string_view(bytes).substr(0, bytes.size() - sizeof stored)) != stored)
    throw bad("is damaged (checksum mismatch)");
  const std::size_t eol = bytes.find('\n', first_eol + 1);
  if (eol == std::string::npos) throw bad("has no header");
  Checkpoint c;
  c.format_version = version;
  std::size_t n = 0, pairs = 0, walls = 0;
  try {
    const auto h = nlohmann::json::parse(bytes.substr(first_eol + 1, eol - first_eol - 1));
    c.scene_toml = h.at("scene_toml");
    c.overrides = h.at("overrides").get<std::vector<std::string>>();
    c.scene_origin = h.at("scene_origin");
    c.scheme = h.at("scheme");
    c.step = h.at("step");
    c.time = h.at("time");
    c.frames_written = h.at("frames_written");
    c.force_evaluations = h.at("force_evaluations");
    c.wall_seconds = h.at("wall_seconds");
    c.energy_bound = h.at("energy_bound");
    c.settling_pending = h.value("settling_pending", false);
    n = h.at("grains");
    if (version >= 2) {
      if (h.at("byte_order") != "little-endian") throw bad("names a byte order other than little-endian");
      if (h.at("arrays") != section_names())
        throw bad("holds the arrays " + h.at("arrays").dump() + "; this drumdem reads " + section_names().dump());
    }
    // The grain count is compared with the file's own size before anything is sized from it,
    // so a hostile count cannot overflow the byte count or allocate beyond the file.
    if (n > bytes.size() / (arrays * sizeof(double))) throw bad("has the wrong size for its grain count");
    if (version >= 3) {
      // Contact history (version 3): the names of a contact's numbers, sized like the grains.
      c.history.fields = h.at("contact_fields").get<std::vector<std::string>>();
      if (c.history.fields.size() > 8) throw bad("names more contact fields than any contact law has");
      pairs = h.at("contact_pairs");
      const auto& o = h.at("largest_overlap");
      c.largest_overlap = {o.at("fraction"), o.at("grain"), o.at("partner"), o.at("time")};
      const auto names_a_grain = [&](int k) { return k >= -1 && (k < 0 || static_cast<std::size_t>(k) < n); };
      if (!names_a_grain(c.largest_overlap.grain) || !names_a_grain(c.largest_overlap.partner))
        throw bad("names a largest overlap between grains it does not hold");
      walls = h.at("wall_contacts");
      if (pairs > bytes.size() / (2 * sizeof(std::uint64_t))) throw bad("has the wrong size for its contact count");
      if (walls != 0 && (walls != n || c.history.fields.empty())) throw bad("has an inconsistent wall contact count");
      if (pairs != 0 && c.history.fields.empty()) throw bad("has contact pairs without contact fields");
    }
    if (h.at("bytes").get<std::size_t>() != payload_bytes(version, n, c.history.fields.size(), pairs, walls))
      throw bad("has an inconsistent header");
  } catch (const nlohmann::json::exception& e) {
    throw bad(std::string("has an unreadable header: ") + e.what());
  }
  if (bytes.size() != eol + 1 + payload_bytes(version, n, c.history.fields.size(), pairs, walls) + sizeof stored)
    throw bad("has the wrong size for its grain count");
  c.grains.resize(n);
  c.carried.resize(n);
  const char* p = bytes.data() + eol + 1;
  for_each_array(c.grains, c.carried, [&](const char*, std::vector<double>& v) {
    read_doubles(p, v);
    p += n * sizeof(double);
  });
  ContactHistory& history = c.history;
  history.first.resize(pairs);
  history.second.resize(pairs);
  for (auto* side : {&history.first, &history.second})
    for (auto& index : *side) {
      const std::uint64_t v = read_little_endian(p);
      p += sizeof v;
      if (v >= n) throw bad("names a contact with grain " + std::to_string(v) + " of " + std::to_string(n));
      index = static_cast<std::int64_t>(v);
    }
  for (std::size_t k = 0; k < pairs; ++k) {
    const bool ordered = history.first[k] < history.second[k] &&
                         (k == 0 || history.first[k - 1] < history.first[k] ||
                          (history.first[k - 1] == history.first[k] && history.second[k - 1] < history.second[k]));
    if (!ordered) throw bad("lists its contacts out of canonical order");
  }
  history.pair_values.resize(pairs * history.fields.size());
  read_doubles(p, history.pair_values);
  p += history.pair_values.size() * sizeof(double);
  history.wall_values.resize(walls * history.fields.size());
  read_doubles(p, history.wall_values);
  for (const auto* values : {&history.pair_values, &history.wall_values})
    for (const double v : *values)
      if (!std::isfinite(v)) throw bad("holds a non-finite contact state");
  p += history.wall_values.size() * sizeof(double);
  if (version >= 4) {  // before it, the grains were always in id order (resize made them so)
    for (auto& id : c.grains.id) {
      const std::uint64_t v = read_little_endian(p);
      p += sizeof v;
      id = v < n ? static_cast<int>(v) : -1;
    }
    if (!ids_are_a_permutation(c.grains.id))
      throw bad("has grain ids that are not 0 to " + std::to_string(n - 1) + ", each once");
  }
  return c;
}

}  // namespace drumdem
