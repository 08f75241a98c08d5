// SPDX-License-Identifier: MIT
// What the imaging experiments (fine, calibration, pet) share: the lab run with a string-geometry
// error, its log as a recorded motion, and the fine-correction tables and figures.
#pragma once

#include <string>

#include "experiment.hpp"
#include "lab_run.hpp"
#include "petmoco/pet/fine_study.hpp"
#include "petmoco/pet/recorded_motion.hpp"
#include "petmoco/pet/string_geometry_error.hpp"

namespace petmoco::experiment {

/// The relative motion of a lab run: the plant's truth and the encoder-measured pose (the
/// converged forward-kinematics samples) at every 1 kHz read, in nanoseconds.
pet::RecordedMotion recordedMotion(const LabSeries& series);

/// The closed-loop lab (the paper's complete system: UR3 replaying the head, UR5 compensating)
/// with the plant's string geometry perturbed by `error` while the host computes with
/// `host_geometry` (the options' geometry when null). Returns the run's series.
LabSeries runClosedLoop(Context& ctx, const pet::StringGeometryError& error, double* duration_s,
                        const kin::StringPlatform* host_geometry = nullptr);

/// Writes `<stem>.csv`: t_s, motion_mm and each series' residual as
/// `<detector>_<reconstruction>_mm` (NaN where a group had no result), the figures' input.
void writeFineSeries(Context& ctx, const pet::FineResult& result, const std::string& stem);

/// Adds the table of every (detector, reconstruction) to the report.
void reportFineTable(Context& ctx, const pet::FineResult& result, const std::string& title);

/// The budget of one pipeline as a report table and `<stem>.csv`.
void reportBudget(Context& ctx, const std::vector<pet::BudgetTerm>& budget,
                  const std::string& pipeline, const std::string& stem);

/// The name of a pipeline for the report: "trail_end + ring_then_correct".
std::string pipelineName(imaging::DetectorKind d, pet::Reconstruction r);

}  // namespace petmoco::experiment
