# The physics library: grains, scenes, effects, the force kernel, the cell grid, output.
# It includes nothing from integrators/ or above.
add_library(drumdem_core
  scene/scene.cpp
  scene/scene_json.cpp
  scene/toml_text.cpp
  scene/toml_reader.cpp
  scene/initial_state.cpp
  scene/derived.cpp
  core/grain_order.cpp
  physics/cell_grid.cpp
  physics/neighbour_list.cpp
  physics/thread_team.cpp
  physics/kernel_factory.cpp
  io/atomic_file.cpp
  io/frame_writer.cpp
  io/vtk_frame.cpp
  io/checkpoint.cpp
  measure/run_frames.cpp
  measure/statistics.cpp
  measure/surface.cpp
  measure/profile.cpp
  measure/dury.cpp)
target_include_directories(drumdem_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(drumdem_core PUBLIC toml11::toml11 nlohmann_json::nlohmann_json GSL::gsl OpenMP::OpenMP_CXX Boost::headers)
