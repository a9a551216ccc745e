#include "io/vtk_frame.hpp"

#include <bit>
#include <cmath>
#include <cstring>

namespace drumdem {

static_assert(std::endian::native == std::endian::little, "the .vtp frames are written little endian as they lie");

namespace {

// The arrays in the order they are appended; components per grain.
struct ArrayLayout {
  const char* name;
  const char* type;
  int components;
};
constexpr ArrayLayout layout[] = {
    {"radius", "Float64", 1}, {"velocity", "Float64", 3}, {"omega", "Float64", 1},
    {"id", "Int64", 1},       {"Points", "Float64", 3},
};
constexpr std::size_t arrays = std::size(layout);

template <class T>
void append_raw(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

std::string tag(const ArrayLayout& a, std::uint64_t offset) {
  std::string t = std::string("<DataArray type=\"") + a.type + "\"";
  if (std::strcmp(a.name, "Points") != 0) t += std::string(" Name=\"") + a.name + "\"";
  if (a.components > 1) t += " NumberOfComponents=\"" + std::to_string(a.components) + "\"";
  return t + " format=\"appended\" offset=\"" + std::to_string(offset) + "\"/>\n";
}

}  // namespace

std::string vtk_frame(const Grains& g) {
  const std::size_t n = g.size();
  std::uint64_t offsets[arrays];
  std::uint64_t at = 0;
  for (std::size_t a = 0; a < arrays; ++a) {
    offsets[a] = at;
    at += 8 + 8 * static_cast<std::uint64_t>(layout[a].components) * n;
  }
  std::string out;
  out.reserve(1024 + at);
  out += "<?xml version=\"1.0\"?>\n";
  out += "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
  out += "<PolyData>\n<Piece NumberOfPoints=\"" + std::to_string(n) +
         "\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
  out += "<PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
  for (std::size_t a = 0; a < 4; ++a) out += tag(layout[a], offsets[a]);
  out += "</PointData>\n<Points>\n" + tag(layout[4], offsets[4]) + "</Points>\n</Piece>\n</PolyData>\n";
  out += "<AppendedData encoding=\"raw\">\n_";
  const auto block = [&](int components) { append_raw(out, std::uint64_t{8} * components * n); };
  block(1);
  for (std::size_t i = 0; i < n; ++i) append_raw(out, g.radius[i]);
  block(3);
  for (std::size_t i = 0; i < n; ++i) {
    append_raw(out, g.vx[i]);
    append_raw(out, g.vy[i]);
    append_raw(out, 0.0);
  }
  block(1);
  for (std::size_t i = 0; i < n; ++i) append_raw(out, g.omega[i]);
  block(1);
  for (std::size_t i = 0; i < n; ++i) append_raw(out, static_cast<std::int64_t>(i));
  block(3);
  for (std::size_t i = 0; i < n; ++i) {
    append_raw(out, g.x[i]);
    append_raw(out, g.y[i]);
    append_raw(out, 0.0);
  }
  out += "\n</AppendedData>\n</VTKFile>\n";
  return out;
}

VtkColumns parse_vtk_frame(std::string_view bytes, const std::string& name) {
  const auto fail = [&](const std::string& why) -> VtkFrameError { return VtkFrameError(name + ": " + why); };
  const std::string_view start = "<AppendedData encoding=\"raw\">\n_";
  const std::size_t data_at = bytes.find(start);
  if (data_at == std::string_view::npos) throw fail("no raw appended data: not a binary .vtp frame written by drumdem");
  const std::string_view header = bytes.substr(0, data_at);
  const std::size_t data = data_at + start.size();
  if (header.find("<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">") ==
      std::string_view::npos)
    throw fail("expected a little-endian VTK XML PolyData file with UInt64 headers");

  // The number after `key="` in `text`: at most 16 digits.
  const auto attribute = [&](std::string_view text, const std::string& key) {
    const std::string look = key + "=\"";
    const std::size_t at = text.find(look);
    if (at == std::string_view::npos) throw fail("no " + key);
    std::uint64_t value = 0;
    std::size_t i = at + look.size(), digits = 0;
    for (; i < text.size() && text[i] >= '0' && text[i] <= '9' && digits < 16; ++i, ++digits)
      value = value * 10 + static_cast<std::uint64_t>(text[i] - '0');
    if (digits == 0 || i >= text.size() || text[i] != '"') throw fail(key + " is not a count");
    return value;
  };
  const std::uint64_t n = attribute(header, "NumberOfPoints");
  if (n > (std::uint64_t{1} << 32)) throw fail("NumberOfPoints = " + std::to_string(n) + " is too many grains");

  const auto read_block = [&](const ArrayLayout& a, std::uint64_t offset) {
    const std::uint64_t expected = 8 * static_cast<std::uint64_t>(a.components) * n;
    if (offset > bytes.size() - data || bytes.size() - data - offset < 8 + expected)
      throw fail(std::string(a.name) + ": its block runs past the end of the file");
    std::uint64_t length = 0;
    std::memcpy(&length, bytes.data() + data + offset, 8);
    if (length != expected)
      throw fail(std::string(a.name) + ": its block holds " + std::to_string(length) + " bytes; expected " +
                 std::to_string(expected) + " for " + std::to_string(n) + " grains");
    return bytes.data() + data + offset + 8;
  };
  // The layout the writer produces, and no other: each array where it puts it, with its
  // components, appended raw.
  std::uint64_t expected_offset[arrays];
  for (std::size_t a = 0, at = 0; a < arrays; ++a) {
    expected_offset[a] = at;
    at += 8 + 8 * static_cast<std::uint64_t>(layout[a].components) * n;
  }
  VtkColumns c;
  const auto doubles = [&](const char* from, std::size_t stride, std::size_t component, std::vector<double>& to,
                           const char* what) {
    to.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      std::memcpy(&to[i], from + 8 * (stride * i + component), 8);
      if (!std::isfinite(to[i])) throw fail(std::string(what) + " of grain " + std::to_string(i) + " is not finite");
    }
  };
  // The third component of a 3-vector is 0 in a 2D frame; anything else is not drumdem's.
  const auto planar = [&](const char* from, const char* what) {
    for (std::size_t i = 0; i < n; ++i) {
      double z = 0;
      std::memcpy(&z, from + 8 * (3 * i + 2), 8);
      if (z != 0.0) throw fail(std::string(what) + " of grain " + std::to_string(i) + " is not 0: not a 2D frame");
    }
  };
  for (std::size_t index = 0; index < arrays; ++index) {
    const ArrayLayout& a = layout[index];
    const std::string opening = std::string("<DataArray type=\"") + a.type + "\"" +
                                (std::strcmp(a.name, "Points") == 0 ? "" : std::string(" Name=\"") + a.name + "\"");
    const bool points = std::strcmp(a.name, "Points") == 0;  // the one array without a Name, inside <Points>
    const std::size_t points_at = header.find("<Points>");
    if (points && points_at == std::string_view::npos) throw fail("no <Points> element");
    const std::size_t at = header.find(opening, points ? points_at : 0);
    if (at == std::string_view::npos) throw fail(std::string("no ") + a.type + " array " + a.name);
    const std::size_t end = header.find("/>", at);
    if (end == std::string_view::npos) throw fail(std::string("the ") + a.name + " array's tag is not closed");
    const std::string_view array_tag = header.substr(at, end - at);
    const bool components_as_written =
        a.components == 1
            ? array_tag.find("NumberOfComponents") == std::string_view::npos
            : array_tag.find("NumberOfComponents=\"" + std::to_string(a.components) + "\"") != std::string_view::npos;
    if (!components_as_written)
      throw fail(std::string(a.name) + ": expected " + std::to_string(a.components) + " component(s) a grain");
    if (array_tag.find("format=\"appended\"") == std::string_view::npos)
      throw fail(std::string(a.name) + ": expected format=\"appended\"");
    const std::uint64_t offset = attribute(array_tag, "offset");
    if (offset != expected_offset[index])
      throw fail(std::string(a.name) + ": offset " + std::to_string(offset) + "; drumdem writes it at " +
                 std::to_string(expected_offset[index]));
    const char* block = read_block(a, offset);
    if (std::strcmp(a.name, "radius") == 0) {
      doubles(block, 1, 0, c.radius, "radius");
      for (std::size_t i = 0; i < n; ++i)
        if (!(c.radius[i] > 0)) throw fail("radius of grain " + std::to_string(i) + " is not > 0");
    } else if (std::strcmp(a.name, "velocity") == 0) {
      doubles(block, 3, 0, c.vx, "vx");
      doubles(block, 3, 1, c.vy, "vy");
      planar(block, "vz");
    } else if (std::strcmp(a.name, "omega") == 0) {
      doubles(block, 1, 0, c.omega, "omega");
    } else if (std::strcmp(a.name, "Points") == 0) {
      doubles(block, 3, 0, c.x, "x");
      doubles(block, 3, 1, c.y, "y");
      planar(block, "z");
    }
  }
  return c;
}

}  // namespace drumdem
