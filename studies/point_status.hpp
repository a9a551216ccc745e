#pragma once
// How a study point ended, as its point.json records it (and the report reads back).
#include <optional>
#include <string_view>

namespace drumdem {

enum class PointStatus {
  completed,        // run and analysis done: the point has observables
  failed,           // the run stopped at a numerical fault (or ended otherwise than completed)
  refused,          // its scene was refused before the run started
  analysis_failed,  // the run completed but could not be measured
  pending,          // not run yet, or its run was interrupted: a partial report (--report-only)
};

inline std::string_view to_string(PointStatus status) {
  switch (status) {
    case PointStatus::completed:
      return "completed";
    case PointStatus::failed:
      return "failed";
    case PointStatus::refused:
      return "refused";
    case PointStatus::analysis_failed:
      return "analysis_failed";
    case PointStatus::pending:
      return "pending";
  }
  return "unknown";
}

inline std::optional<PointStatus> parse_point_status(std::string_view text) {
  for (PointStatus s : {PointStatus::completed, PointStatus::failed, PointStatus::refused, PointStatus::analysis_failed,
                        PointStatus::pending})
    if (to_string(s) == text) return s;
  return std::nullopt;
}

}  // namespace drumdem
