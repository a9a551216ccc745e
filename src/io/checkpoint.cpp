#include "io/checkpoint.hpp"

#include <cstring>
#include <fstream>
#include <iterator>

#include <nlohmann/json.hpp>

#include "io/atomic_file.hpp"

namespace drumdem {

namespace {
constexpr std::string_view magic = "drumdem-checkpoint 1\n";

std::uint64_t fnv1a(std::string_view bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

// The arrays in file order; G and A are Grains and Accelerations, const or not.
template <class G, class A, class F>
void for_each_array(G& g, A& a, F&& f) {
  for (auto* v : {&g.x, &g.y, &g.vx, &g.vy, &g.omega, &g.radius, &g.mass, &g.inertia, &g.inverse_mass,
                  &g.inverse_inertia, &a.ax, &a.ay, &a.alpha})
    f(*v);
}
constexpr std::size_t arrays = 13;
}  // namespace

std::filesystem::path checkpoint_path(const std::filesystem::path& run_directory) {
  return run_directory / "checkpoint.bin";
}

void write_checkpoint(const std::filesystem::path& file, const Checkpoint& c) {
  const std::size_t n = c.grains.size();
  nlohmann::json header = {{"scene_toml", c.scene_toml},
                           {"overrides", c.overrides},
                           {"scene_origin", c.scene_origin},
                           {"scheme", c.scheme},
                           {"step", c.step},
                           {"time", c.time},
                           {"frames_written", c.frames_written},
                           {"force_evaluations", c.force_evaluations},
                           {"wall_seconds", c.wall_seconds},
                           {"energy_bound", c.energy_bound},
                           {"grains", n},
                           {"bytes", arrays * n * sizeof(double)}};
  if (c.settling_pending) header["settling_pending"] = true;  // absent from every other checkpoint
  std::string out(magic);
  out += header.dump();
  out += '\n';
  // A scheme that has not evaluated forces yet carries no acceleration: written as zeros.
  for_each_array(c.grains, c.carried, [&](const std::vector<double>& v) {
    if (v.size() == n)
      out.append(reinterpret_cast<const char*>(v.data()), n * sizeof(double));
    else
      out.append(n * sizeof(double), '\0');
  });
  const std::uint64_t sum = fnv1a(out);
  out.append(reinterpret_cast<const char*>(&sum), sizeof sum);
  write_file_atomically(file, out);
}

Checkpoint read_checkpoint(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw CheckpointError("no checkpoint at " + file.string() + " (was the run started by this version of drumdem?)");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto bad = [&](const std::string& why) { return CheckpointError("checkpoint " + file.string() + " " + why); };
  if (bytes.compare(0, magic.size(), magic) != 0)
    throw bad("is not a drumdem checkpoint (no 'drumdem-checkpoint 1' line)");
  if (bytes.size() < magic.size() + sizeof(std::uint64_t)) throw bad("is truncated");
  std::uint64_t stored;
  std::memcpy(&stored, bytes.data() + bytes.size() - sizeof stored, sizeof stored);
  if (fnv1a(std::string_view(bytes).substr(0, bytes.size() - sizeof stored)) != stored)
    throw bad("is damaged (checksum mismatch)");
  const std::size_t eol = bytes.find('\n', magic.size());
  if (eol == std::string::npos) throw bad("has no header");
  Checkpoint c;
  std::size_t n = 0;
  try {
    const auto h = nlohmann::json::parse(bytes.substr(magic.size(), eol - magic.size()));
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
    if (h.at("bytes").get<std::size_t>() != arrays * n * sizeof(double)) throw bad("has an inconsistent header");
  } catch (const nlohmann::json::exception& e) {
    throw bad(std::string("has an unreadable header: ") + e.what());
  }
  if (bytes.size() != eol + 1 + arrays * n * sizeof(double) + sizeof stored)
    throw bad("has the wrong size for its grain count");
  c.grains.resize(n);
  c.carried.resize(n);
  const char* p = bytes.data() + eol + 1;
  for_each_array(c.grains, c.carried, [&](std::vector<double>& v) {
    std::memcpy(v.data(), p, n * sizeof(double));
    p += n * sizeof(double);
  });
  return c;
}

}  // namespace drumdem
