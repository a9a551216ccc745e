# Time integration: the four schemes (header-only, templated on the force kernel) and the
# run's time loop. Depends on src/ only.
add_library(drumdem_integrators integrators.cpp simulation.cpp settling.cpp stability.cpp)
find_package(Eigen3 REQUIRED NO_MODULE)
target_include_directories(drumdem_integrators PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(drumdem_integrators PUBLIC drumdem_core PRIVATE Eigen3::Eigen)
