// libFuzzer target: the frame readers, CSV (parse_frame_csv) and binary VTK (parse_frame_vtp; an
// input that starts as XML goes there), what `drumdem analyse` and [grains] from read from files
// another tool may have written. Refusals (FrameError) are expected; anything else is a bug.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "measure/run_frames.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  std::istringstream in(bytes);
  try {
    if (bytes.rfind("<?xml", 0) == 0)
      drumdem::parse_frame_vtp(bytes, "fuzzed.vtp");
    else
      drumdem::parse_frame_csv(in, "fuzzed.csv");
  } catch (const drumdem::FrameError&) {
  }
  return 0;
}
