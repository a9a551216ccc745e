# Drivers that turn runs into figures and reports (gnuplot scripts next to CSV data).
add_library(drumdem_studies gnuplot.cpp verification_report.cpp analysis_figures.cpp series.cpp study_file.cpp study_analysis.cpp study_report.cpp)
target_include_directories(drumdem_studies PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(drumdem_studies PUBLIC drumdem_verification)
