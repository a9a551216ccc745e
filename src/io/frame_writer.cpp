#include "io/frame_writer.hpp"

#include <charconv>
#include <cstdio>

#include "io/atomic_file.hpp"
#include "io/vtk_frame.hpp"

namespace drumdem {

namespace {
void append(std::string& out, double v) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  out.append(buffer, result.ptr);
}

std::string frame_name(int frame) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "frame_%06d", frame);
  return buffer;
}

}  // namespace

FrameWriter::FrameWriter(std::filesystem::path run_directory, FrameFormat format, bool paraview)
    : directory_(std::move(run_directory)), format_(format), vtp_(paraview || format == FrameFormat::vtk) {
  std::filesystem::create_directories(directory_ / "frames");
}

std::string FrameWriter::frame_csv(const Grains& g) {
  std::string out = "id,x,y,vx,vy,omega,radius\n";
  out.reserve(g.size() * 140 + 64);
  for (std::size_t i = 0; i < g.size(); ++i) {
    out += std::to_string(i);
    for (double v : {g.x[i], g.y[i], g.vx[i], g.vy[i], g.omega[i], g.radius[i]}) {
      out += ',';
      append(out, v);
    }
    out += '\n';
  }
  return out;
}

void FrameWriter::write(const Grains& grains, int frame, double time) {
  const std::string name = frame_name(frame);
  if (format_ == FrameFormat::csv) write_file_atomically(directory_ / "frames" / (name + ".csv"), frame_csv(grains));
  if (vtp_) write_file_atomically(directory_ / "frames" / (name + ".vtp"), vtk_frame(grains));
  entries_.push_back({frame, time, name});
}

void FrameWriter::adopt(const std::vector<double>& times) {
  entries_.clear();
  for (std::size_t k = 0; k < times.size(); ++k)
    entries_.push_back({static_cast<int>(k), times[k], frame_name(static_cast<int>(k))});
}

void FrameWriter::write_indexes() const {
  std::string index = "frame,time,file\n";
  std::string pvd =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
      "byte_order=\"LittleEndian\">\n<Collection>\n";
  for (const auto& e : entries_) {
    index += std::to_string(e.frame) + "," + exact_text(e.time) + "," + e.name + extension() + "\n";
    pvd +=
        "<DataSet timestep=\"" + exact_text(e.time) + "\" group=\"\" part=\"0\" file=\"frames/" + e.name + ".vtp\"/>\n";
  }
  pvd += "</Collection>\n</VTKFile>\n";
  write_file_atomically(directory_ / "frames" / "index.csv", index);
  if (vtp_) write_file_atomically(directory_ / "frames.pvd", pvd);
}

std::filesystem::path FrameWriter::last_frame() const {
  if (entries_.empty()) return {};
  return directory_ / "frames" / (entries_.back().name + extension());
}

}  // namespace drumdem
