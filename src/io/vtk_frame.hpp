#pragma once
// A frame as binary VTK XML PolyData (.vtp, "appended" raw data, UInt64 block headers, little
// endian): the same columns as the CSV frame (points x, y, 0; point data radius, velocity
// (vx, vy, 0), omega, id) as Float64 and Int64, so the state is held bit for bit in 72 bytes a
// grain, against about 95 for the CSV's shortest round-trip text, and written and read without
// any number formatting. ParaView and VTK's Python reader (vtkXMLPolyDataReader, pyvista, meshio)
// read it as it is. The reader accepts the layout this writer produces and nothing looser: it is
// for drumdem's own frames (and is fuzzed, so a hostile file is an error, never a crash).
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "core/grains.hpp"

namespace drumdem {

std::string vtk_frame(const Grains& grains);

struct VtkFrameError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct VtkColumns {
  std::vector<double> x, y, vx, vy, omega, radius;
};

// Throws VtkFrameError naming `name` and what is wrong (a missing array, a block that runs past
// the end of the file, a count that disagrees with NumberOfPoints).
VtkColumns parse_vtk_frame(std::string_view bytes, const std::string& name);

}  // namespace drumdem
