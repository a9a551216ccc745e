# Verification catalogue (analytic and SUNDIALS references): see verification/README.md.
add_library(drumdem_verification INTERFACE)
target_include_directories(drumdem_verification INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(drumdem_verification INTERFACE drumdem_integrators)
