# Verification catalogue: analytic references driven through the production kernel and
# integrators (never a copy of them).
# catalogue.cpp runs the groups, one file each, in a fixed order (catalogue_groups.hpp).
add_library(drumdem_verification drive.cpp two_grain_collision.cpp convergence.cpp catalogue.cpp catalogue_groups.cpp
  collision_ladders.cpp stability_checks.cpp energy_checks.cpp closed_form_checks.cpp static_friction_checks.cpp reference_checks.cpp frictional_reference_checks.cpp
  hard_case_checks.cpp energy.cpp golden.cpp cvode_reference.cpp frictional_reference.cpp arkode_comparison.cpp)
target_include_directories(drumdem_verification PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(drumdem_verification PUBLIC drumdem_integrators GSL::gsl Eigen3::Eigen nlohmann_json::nlohmann_json SUNDIALS::cvode SUNDIALS::arkode SUNDIALS::nvecserial)
