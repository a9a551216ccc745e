# Time integration: the schemes (header-only, templated on the force kernel) and the run's time
# loop. Depends on src/ only. drumdem_schemes is the schemes' registry alone (make_integrator,
# integrator_names): what checking a scene or a study file needs, so that the study parser and
# its fuzz target do not compile the time loop, which instantiates every scheme x force kernel.
add_library(drumdem_schemes integrators.cpp)
target_include_directories(drumdem_schemes PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(drumdem_schemes PUBLIC drumdem_core)
add_library(drumdem_integrators simulation.cpp settling.cpp stability.cpp)
find_package(Eigen3 REQUIRED NO_MODULE)
target_include_directories(drumdem_integrators PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(drumdem_integrators PUBLIC drumdem_schemes drumdem_core PRIVATE Eigen3::Eigen)
