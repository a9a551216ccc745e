# The command-line tool.
add_library(drumdem_app
  run_scene.cpp run_manifest.cpp resume.cpp scene_input.cpp run_command.cpp point_process.cpp
  verify_command.cpp analyse_command.cpp study_command.cpp ${DRUMDEM_BUILD_FINGERPRINT_SOURCE})
find_package(Threads REQUIRED)
target_include_directories(drumdem_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(drumdem_app PUBLIC drumdem_studies drumdem_verification Threads::Threads)
# drumdem/engine_fingerprint.hpp, build_fingerprint.cpp and drumdem/version.hpp, made in the top
# directory
add_dependencies(drumdem_app drumdem_engine_fingerprint drumdem_build_fingerprint drumdem_version)
# Distributed studies: with Open MPI (Debian: libopenmpi-dev) the study command spreads its
# points over the ranks of mpirun; without it, everything builds and studies run serially.
if(MPI_CXX_FOUND)
  target_link_libraries(drumdem_app PUBLIC MPI::MPI_CXX)
  target_compile_definitions(drumdem_app PRIVATE DRUMDEM_WITH_MPI)
  message(STATUS "drumdem: MPI found, distributed studies enabled")
else()
  message(STATUS "drumdem: MPI not found, studies run in one process")
endif()

add_executable(drumdem main.cpp)
target_link_libraries(drumdem PRIVATE drumdem_app CLI11::CLI11)
add_dependencies(drumdem drumdem_version)
