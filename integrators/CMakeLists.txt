# Time integration: the schemes (header-only, templated on the force kernel) and the run's time
# loop. Depends on src/ only. drumdem_schemes is the schemes' registry alone (make_integrator,
# integrator_names): what checking a scene or a study file needs, so that the study parser and
# its fuzz target do not compile the schemes' steppers, which instantiate every scheme x force kernel.
add_library(drumdem_schemes integrators.cpp)
target_include_directories(drumdem_schemes PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(drumdem_schemes PUBLIC drumdem_core)
# The schemes meet the force kernel's contact laws in scene_steppers/, one translation unit per
# scheme (scene_stepper.hpp), so that the build compiles them in parallel and only once.
file(GLOB scene_steppers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scene_steppers/*.cpp)
add_library(drumdem_integrators simulation.cpp settling.cpp stability.cpp scene_stepper.cpp ${scene_steppers})
find_package(Eigen3 REQUIRED NO_MODULE)
target_include_directories(drumdem_integrators PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(drumdem_integrators PUBLIC drumdem_schemes drumdem_core PRIVATE Eigen3::Eigen)
