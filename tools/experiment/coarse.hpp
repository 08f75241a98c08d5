// SPDX-License-Identifier: MIT
// The analysis of a coarse-correction run (the paper's Fig. 8 quantities), shared by the coarse
// experiment and the experiments that compare controllers on the same input (predictive).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "experiment.hpp"
#include "lab_run.hpp"

namespace petmoco::experiment {

/// From t = kCoarseSkipS (the start from rest into a trajectory in mid-stride is left out).
inline constexpr double kCoarseSkipS = 1.0;
/// The paper's coarse figures used in the analysis: typical lag (s) and mean x-y error (mm).
inline constexpr double kPaperTypicalLagS = 0.055;
inline constexpr double kPaperMeanXyMm = 5.8;

/// The tracking error, lag and clearance of one lab run with the UR5 compensating.
struct CoarseResult {
  /// |t_ring_helmet| (x-y part, mm), |t_ring_helmet| (mm) and the rotation angle (deg) of the
  /// strings' 1 kHz measurement, from t = kCoarseSkipS; all_xy over the entire run.
  std::vector<double> exy, exyz, erot, all_xy;
  /// The same against the plant's exact relative pose (simulation only).
  std::vector<double> txy, txyz, trot;
  /// Sliding-window lags (s) of the ring behind the head per axis (x, y, z, rx, ry, rz, UR5 base
  /// frame) and the translation axes' together.
  std::array<std::vector<double>, 6> lags_axis;
  std::vector<double> lags_t;
  /// The safety monitor's clearance (mm) at every UR5 cycle (finite values).
  std::vector<double> clearance_mm;
  /// |head x-y(t) - head x-y(t - typical lag)| (mm): what a pure delay leaves on this input.
  std::vector<double> delay_xy;
  /// The same for a pure delay by the paper's typical lag (55 ms).
  std::vector<double> paper_delay_xy;
  /// The pure delay (s) whose mean x-y error on this input is the paper's 5.8 mm (NaN if none
  /// up to 200 ms).
  double paper_mean_delay_s = 0.0;
  double typical_lag_s = 0.0;
};

/// One line for the report: the UR5 law and the estimator of `config`, with their parameters.
std::string describeControllers(const cosim::LabConfig& config);

/// Analyses `series` and writes the figure data (coarse_figure.csv, coarse_clearance.csv) into
/// the context's folder.
CoarseResult analyseCoarse(Context& context, const LabSeries& series);

}  // namespace petmoco::experiment
