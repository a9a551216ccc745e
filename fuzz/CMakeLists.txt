# Fuzz targets (clang + libFuzzer), built only with -DDRUMDEM_FUZZ=ON (see scripts/fuzz.sh).
foreach(target fuzz_scene fuzz_study)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE drumdem_studies)
  target_compile_definitions(${target} PRIVATE DRUMDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
