# The study-file parser on its own (it loads every point's scene and checks its scheme), so that
# fuzz/fuzz_study links only what the parser needs.
add_library(drumdem_study_file study_file.cpp)
target_include_directories(drumdem_study_file PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(drumdem_study_file PUBLIC drumdem_schemes)

# Drivers that turn runs into figures and reports (gnuplot scripts next to CSV data).
add_library(drumdem_studies gnuplot.cpp verification_report.cpp analysis_figures.cpp series.cpp study_analysis.cpp study_report.cpp richardson.cpp thesis_claims.cpp)
target_include_directories(drumdem_studies PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(drumdem_studies PUBLIC drumdem_study_file drumdem_verification)
add_dependencies(drumdem_studies drumdem_version)  # verification_report.cpp: drumdem/version.hpp
