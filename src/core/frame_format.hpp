#pragma once
// How a run writes its frames (run.frame_format; io/frame_writer.hpp): csv, the default, or
// vtk, binary VTK XML PolyData for large runs.
namespace drumdem {

enum class FrameFormat { csv, vtk };

inline const char* frame_format_key(FrameFormat f) { return f == FrameFormat::csv ? "csv" : "vtk"; }

}  // namespace drumdem
