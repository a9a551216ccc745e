# The command-line tool.
add_library(drumdem_app run_command.cpp verify_command.cpp analyse_command.cpp)
target_include_directories(drumdem_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(drumdem_app PUBLIC drumdem_studies drumdem_verification)

add_executable(drumdem main.cpp)
target_link_libraries(drumdem PRIVATE drumdem_app CLI11::CLI11)
