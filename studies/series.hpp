#pragma once
// `drumdem analyse --series RUN...`: gathers analysed runs (each RUN/analysis/measurements.json)
// into series.csv and series.json, plots the thesis's parameter studies (angles against Fr for
// each Bo, against Bo for each Fr, against mu; velocity profiles together; plug-flow depth,
// isoperimetric ratio and fluctuations against Fr and Bo) and fits the cohesive Dury model to
// the global angles (c with its uncertainty and the residual, figure dury_fit.png).
#include <filesystem>
#include <vector>

namespace drumdem {

void write_series(const std::vector<std::filesystem::path>& runs, const std::filesystem::path& out);

}  // namespace drumdem
