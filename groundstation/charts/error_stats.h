/// @file
/// Error of one chart line against another over the visible window: the live RMSE / bias / MSE
/// figures the attitude and stereo panels show beside their charts (the paper's Fig. 7 and
/// Table 2). Pure code on RollingSeries; no Qt widgets.
#pragma once

#include <cstddef>
#include <optional>

#include "charts/rolling_series.h"

namespace vireo::gscharts {

struct ErrorStats {
  std::size_t samples = 0;  ///< estimate points that had a reference around them
  double bias = 0;          ///< mean of estimate - reference
  double rmse = 0;          ///< sqrt(mse)
  double mse = 0;           ///< mean of (estimate - reference)^2
  double max_abs = 0;       ///< largest |estimate - reference|
};

/// Compares every point of `estimate` with `t_s` >= `t_min_s` against `reference` linearly
/// interpolated at the same time. Points outside the reference's time span, or whose neighbouring
/// reference points are more than `max_gap_s` apart (a dropout), are skipped rather than
/// extrapolated. nullopt when no point could be compared. Both series are in the same unit; for
/// angles both are unwrapped degrees (RollingSeries with unwrap), so differences need no wrapping
/// beyond one turn, which is removed.
std::optional<ErrorStats> error_stats(const RollingSeries& estimate, const RollingSeries& reference,
                                      double t_min_s, double max_gap_s = 0.5, bool angle = false);

}  // namespace vireo::gscharts
