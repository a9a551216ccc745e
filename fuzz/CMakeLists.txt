# Fuzz targets (clang + libFuzzer), built only with -DDRUMDEM_FUZZ=ON (see scripts/fuzz.sh).
# They link only what they exercise, so the fuzz build skips the verification catalogue.
add_executable(fuzz_scene fuzz_scene.cpp)
target_link_libraries(fuzz_scene PRIVATE drumdem_core)

add_executable(fuzz_study fuzz_study.cpp)
target_link_libraries(fuzz_study PRIVATE drumdem_study_file)
target_compile_definitions(fuzz_study PRIVATE DRUMDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(fuzz_frame fuzz_frame.cpp)
target_link_libraries(fuzz_frame PRIVATE drumdem_core)

foreach(target fuzz_scene fuzz_study fuzz_frame)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
