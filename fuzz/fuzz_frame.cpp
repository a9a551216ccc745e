// libFuzzer target: the frame CSV reader (parse_frame_csv), what `drumdem analyse` reads from
// files another tool may have written. Refusals (FrameError) are expected; anything else is a bug.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "measure/run_frames.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    drumdem::parse_frame_csv(in, "fuzzed.csv");
  } catch (const drumdem::FrameError&) {
  }
  return 0;
}
