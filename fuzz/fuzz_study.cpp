// libFuzzer target: the study parser and validator (load_study_from_string). The study file is
// taken to live in the repository's studies/ folder, so a fuzzed "scene" key can reach the real
// scenes. Refusals (StudyError) are expected; anything else is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "studies/study_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    drumdem::load_study_from_string(text, DRUMDEM_SOURCE_DIR "/studies/fuzz.toml");
  } catch (const drumdem::StudyError&) {
  }
  return 0;
}
