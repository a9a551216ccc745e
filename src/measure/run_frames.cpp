#include "measure/run_frames.hpp"

#include <charconv>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace drumdem {

namespace {
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  for (std::string cell; std::getline(s, cell, ',');) out.push_back(cell);
  return out;
}

// One line of a CSV file written by drumdem or by another tool: a CRLF line end (RFC 4180's own,
// what spreadsheet and dataframe tools write) and a UTF-8 byte-order mark on the first line are
// accepted and dropped; blank lines (trailing ones included) come back empty for the caller to skip.
bool read_csv_line(std::istream& in, std::string& line, bool first) {
  if (!std::getline(in, line)) return false;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (first && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
  return true;
}

double number(const std::string& text, const std::filesystem::path& file, int line) {
  double v = 0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), v);
  if (result.ec != std::errc() || result.ptr != text.data() + text.size())
    throw std::runtime_error(file.string() + ":" + std::to_string(line) + ": '" + text + "' is not a number");
  return v;
}
}  // namespace

double RunFrames::mean_diameter() const {
  if (frames.empty() || frames.front().size() == 0) return 0;
  double sum = 0;
  for (double r : frames.front().radius) sum += 2 * r;
  return sum / static_cast<double>(frames.front().size());
}

Frame read_frame_csv(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot open frame " + file.string());
  std::string line;
  read_csv_line(in, line, true);
  if (line != "id,x,y,vx,vy,omega,radius")
    throw std::runtime_error(file.string() + ":1: expected the header id,x,y,vx,vy,omega,radius");
  Frame f;
  int number_of_line = 1;
  while (read_csv_line(in, line, false)) {
    ++number_of_line;
    if (line.empty()) continue;
    const auto cells = split(line);
    if (cells.size() != 7)
      throw std::runtime_error(file.string() + ":" + std::to_string(number_of_line) + ": expected 7 columns");
    f.x.push_back(number(cells[1], file, number_of_line));
    f.y.push_back(number(cells[2], file, number_of_line));
    f.vx.push_back(number(cells[3], file, number_of_line));
    f.vy.push_back(number(cells[4], file, number_of_line));
    f.omega.push_back(number(cells[5], file, number_of_line));
    f.radius.push_back(number(cells[6], file, number_of_line));
  }
  return f;
}

RunFrames read_run(const std::filesystem::path& dir, double skip) {
  RunFrames run;
  std::ifstream manifest(dir / "run.json");
  if (!manifest) throw std::runtime_error("no run.json in " + dir.string() + ": is it a drumdem run directory?");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(manifest);
  } catch (const std::exception& e) {
    throw std::runtime_error((dir / "run.json").string() + ": " + e.what());
  }
  const auto& scene = j.at("scene");
  if (scene.contains("drum")) {
    run.drum_radius = scene["drum"]["radius"].get<double>();
    run.drum_angular_velocity = scene["drum"]["rpm"].get<double>() * 2.0 * std::numbers::pi / 60.0;
  }
  run.status = j.value("status", "unknown");
  run.froude = j["derived"].value("froude", 0.0);
  run.bond = j["derived"].value("bond", 0.0);
  std::ifstream index(dir / "frames" / "index.csv");
  if (!index) throw std::runtime_error("no frames/index.csv in " + dir.string());
  std::string line;
  read_csv_line(index, line, true);
  if (line != "frame,time,file")
    throw std::runtime_error((dir / "frames/index.csv").string() + ":1: expected the header frame,time,file");
  int number_of_line = 1;
  while (read_csv_line(index, line, false)) {
    ++number_of_line;
    if (line.empty()) continue;
    const auto cells = split(line);
    if (cells.size() != 3)
      throw std::runtime_error((dir / "frames/index.csv").string() + ":" + std::to_string(number_of_line) +
                               ": expected 3 columns");
    const double time = number(cells[1], dir / "frames/index.csv", number_of_line);
    if (time < skip) continue;
    Frame f = read_frame_csv(dir / "frames" / cells[2]);
    f.index = static_cast<int>(number(cells[0], dir / "frames/index.csv", number_of_line));
    f.time = time;
    run.frames.push_back(std::move(f));
  }
  return run;
}

}  // namespace drumdem
