#include "measure/run_frames.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <numbers>

#include <nlohmann/json.hpp>

#include "io/vtk_frame.hpp"

namespace drumdem {

namespace {
constexpr std::uintmax_t max_manifest_bytes = 256u << 20;
constexpr std::uintmax_t max_frame_bytes = std::uintmax_t{4} << 30;

// Cells between commas, an empty last one included ("a,b," is three cells).
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (std::size_t comma; (comma = line.find(',', start)) != std::string::npos; start = comma + 1)
    out.push_back(line.substr(start, comma - start));
  out.push_back(line.substr(start));
  return out;
}

std::string at_line(const std::string& name, int line) { return name + ":" + std::to_string(line) + ": "; }

// One line of a CSV file written by drumdem or by another tool: a CRLF line end (RFC 4180's own,
// what spreadsheet and dataframe tools write) and a UTF-8 byte-order mark on the first line are
// accepted and dropped; blank lines (trailing ones included) come back empty for the caller to
// skip. A line longer than max_csv_line_bytes is refused before it is held in memory.
bool read_csv_line(std::istream& in, std::string& line, int number, const std::string& name) {
  line.clear();
  std::streambuf* buffer = in.rdbuf();
  int c = buffer->sbumpc();
  if (c == std::char_traits<char>::eof()) return false;
  while (c != std::char_traits<char>::eof() && c != '\n') {
    if (line.size() == max_csv_line_bytes)
      throw FrameError(at_line(name, number) + "the line is longer than " + std::to_string(max_csv_line_bytes) +
                       " bytes; is this a drumdem CSV file?");
    line.push_back(static_cast<char>(c));
    c = buffer->sbumpc();
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (number == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
  return true;
}

double number(const std::string& text, const std::string& name, int line) {
  double v = 0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), v);
  if (result.ec != std::errc() || result.ptr != text.data() + text.size())
    throw FrameError(at_line(name, line) + "'" + text.substr(0, 40) + "' is not a number");
  if (!std::isfinite(v)) throw FrameError(at_line(name, line) + "'" + text + "' is not a finite number");
  return v;
}

// A file another tool may have put there: refused unless it is a regular file of sane size, so
// that neither a device (/dev/zero), a FIFO nor a runaway file can hold analyse up.
std::ifstream open_bounded(const std::filesystem::path& file, std::uintmax_t max_bytes, const std::string& what) {
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (ec || !std::filesystem::exists(status)) throw FrameError("no " + what + " " + file.string());
  if (!std::filesystem::is_regular_file(status))
    throw FrameError(what + " " + file.string() + " is not a regular file");
  const auto size = std::filesystem::file_size(file, ec);
  if (!ec && size > max_bytes)
    throw FrameError(what + " " + file.string() + " is " + std::to_string(size) + " bytes; allowed: at most " +
                     std::to_string(max_bytes));
  std::ifstream in(file, std::ios::binary);
  if (!in) throw FrameError("cannot open " + what + " " + file.string());
  return in;
}

// index.csv's file column: a frame in frames/ itself, never a path that leaves it.
void check_frame_name(const std::string& file, const std::string& name, int line) {
  const bool plain = !file.empty() && file.size() <= 255 && file.find('/') == std::string::npos &&
                     file.find('\\') == std::string::npos && file.find('\0') == std::string::npos && file != "." &&
                     file != "..";
  if (!plain)
    throw FrameError(at_line(name, line) + "the frame file '" + file.substr(0, 60) +
                     "' is not a plain file name in frames/ (no '/', no '..')");
}

int frame_index(const std::string& text, const std::string& name, int line) {
  int v = 0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), v);
  if (result.ec != std::errc() || result.ptr != text.data() + text.size() || v < 0)
    throw FrameError(at_line(name, line) + "the frame number '" + text.substr(0, 40) +
                     "' is not an integer in [0, 2147483647]");
  return v;
}

double manifest_number(const nlohmann::json& j, const char* section, const char* key, const std::string& name) {
  const auto& value = j.at("scene").at(section).at(key);
  if (!value.is_number() || !std::isfinite(value.get<double>()))
    throw FrameError(name + ": scene." + section + "." + key + " is " + value.dump() + ", not a finite number");
  return value.get<double>();
}
}  // namespace

double RunFrames::mean_diameter() const {
  if (frames.empty() || frames.front().size() == 0) return 0;
  double sum = 0;
  for (double r : frames.front().radius) sum += 2 * r;
  return sum / static_cast<double>(frames.front().size());
}

Frame parse_frame_csv(std::istream& in, const std::string& name) {
  std::string line;
  read_csv_line(in, line, 1, name);
  if (line != "id,x,y,vx,vy,omega,radius") throw FrameError(name + ":1: expected the header id,x,y,vx,vy,omega,radius");
  Frame f;
  int number_of_line = 1;
  while (read_csv_line(in, line, ++number_of_line, name)) {
    if (line.empty()) continue;
    const auto cells = split(line);
    if (cells.size() != 7) throw FrameError(at_line(name, number_of_line) + "expected 7 columns");
    f.x.push_back(number(cells[1], name, number_of_line));
    f.y.push_back(number(cells[2], name, number_of_line));
    f.vx.push_back(number(cells[3], name, number_of_line));
    f.vy.push_back(number(cells[4], name, number_of_line));
    f.omega.push_back(number(cells[5], name, number_of_line));
    f.radius.push_back(number(cells[6], name, number_of_line));
    if (!(f.radius.back() > 0)) throw FrameError(at_line(name, number_of_line) + "radius " + cells[6] + " is not > 0");
  }
  return f;
}

Frame read_frame_csv(const std::filesystem::path& file) {
  std::ifstream in = open_bounded(file, max_frame_bytes, "frame");
  return parse_frame_csv(in, file.string());
}

Frame parse_frame_vtp(std::string_view bytes, const std::string& name) {
  try {
    VtkColumns c = parse_vtk_frame(bytes, name);
    Frame f;
    f.x = std::move(c.x);
    f.y = std::move(c.y);
    f.vx = std::move(c.vx);
    f.vy = std::move(c.vy);
    f.omega = std::move(c.omega);
    f.radius = std::move(c.radius);
    return f;
  } catch (const VtkFrameError& e) {
    throw FrameError(e.what());
  }
}

Frame read_frame(const std::filesystem::path& file) {
  if (file.extension() != ".vtp") return read_frame_csv(file);
  std::ifstream in = open_bounded(file, max_frame_bytes, "frame");
  const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  return parse_frame_vtp(bytes, file.string());
}

RunFrames read_run(const std::filesystem::path& dir, double skip) {
  RunFrames run;
  const std::string manifest_name = (dir / "run.json").string();
  if (!std::filesystem::exists(dir / "run.json"))
    throw FrameError("no run.json in " + dir.string() + ": is it a drumdem run directory?");
  std::ifstream manifest = open_bounded(dir / "run.json", max_manifest_bytes, "manifest");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(manifest);
    if (!j.is_object() || !j.contains("scene") || !j["scene"].is_object())
      throw FrameError(manifest_name + ": has no \"scene\" object; is it a drumdem run.json?");
    if (j["scene"].contains("drum")) {
      run.drum_radius = manifest_number(j, "drum", "radius", manifest_name);
      run.drum_angular_velocity = manifest_number(j, "drum", "rpm", manifest_name) * 2.0 * std::numbers::pi / 60.0;
    }
    run.status = j.value("status", "unknown");
    if (j.contains("derived") && j["derived"].is_object()) {
      run.froude = j["derived"].value("froude", 0.0);
      run.bond = j["derived"].value("bond", 0.0);
    }
  } catch (const nlohmann::json::exception& e) {
    throw FrameError(manifest_name + ": " + e.what());
  }
  const std::string index_name = (dir / "frames/index.csv").string();
  if (!std::filesystem::exists(dir / "frames" / "index.csv"))
    throw FrameError("no frames/index.csv in " + dir.string());
  std::ifstream index = open_bounded(dir / "frames" / "index.csv", max_manifest_bytes, "frame index");
  std::string line;
  read_csv_line(index, line, 1, index_name);
  if (line != "frame,time,file") throw FrameError(index_name + ":1: expected the header frame,time,file");
  int number_of_line = 1;
  while (read_csv_line(index, line, ++number_of_line, index_name)) {
    if (line.empty()) continue;
    const auto cells = split(line);
    if (cells.size() != 3) throw FrameError(at_line(index_name, number_of_line) + "expected 3 columns");
    const int frame = frame_index(cells[0], index_name, number_of_line);
    const double time = number(cells[1], index_name, number_of_line);
    check_frame_name(cells[2], index_name, number_of_line);
    if (time < skip) continue;
    Frame f = read_frame(dir / "frames" / cells[2]);
    f.index = frame;
    f.time = time;
    run.frames.push_back(std::move(f));
  }
  return run;
}

}  // namespace drumdem
