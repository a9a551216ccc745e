# Throughput benchmark (Google Benchmark): `build/bench/drum_throughput`.
add_executable(drum_throughput drum_throughput.cpp)
target_link_libraries(drum_throughput PRIVATE drumdem_integrators benchmark::benchmark)
target_compile_definitions(drum_throughput PRIVATE DRUMDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
