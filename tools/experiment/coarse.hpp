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
  /// The typical lag taken apart along the loop (s), each stage's least-squares time shift
  /// (fitShift) on t >= kCoarseSkipS, mean over the translation axes: the strings' raw pose
  /// behind the plant's truth (measurement), the age of the sample the UR5 cycle used (the 1 kHz
  /// hold), the moving-averaged e_x behind the raw pose (filter), the UR5's reported TCP velocity
  /// behind the twist the loop commanded (the robot: next-cycle start, speedl ramp, servo lag),
  /// and what is left of the typical lag (equation 1's own closed-loop dynamics).
  struct LagBudget {
    double measurement_s = NAN, sample_age_s = NAN, filter_s = NAN, robot_s = NAN, rest_s = NAN;
    double mean_k_e_t = NAN;  ///< mean K_e^T over the UR5 cycles (how much is fed forward)
  } budget;
  /// Where the statistics end (s): the run's end, or the first safety stop (LabSeries::stop_t:
  /// the UR5 loop's latch or either robot's protective stop), and why.
  double end_s = 0.0;
  std::string end_reason;
};

/// One line for the report: the UR5 law and the estimator of `config`, with their parameters.
std::string describeControllers(const cosim::LabConfig& config);

/// Analyses `series` and writes the figure data (coarse_figure.csv, coarse_clearance.csv) into
/// the context's folder.
CoarseResult analyseCoarse(Context& context, const LabSeries& series);

}  // namespace petmoco::experiment
