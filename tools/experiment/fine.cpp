// SPDX-License-Identifier: MIT
// fine: the paper's fine motion correction (section "Fine Motion Correction", Fig. "Norm of
// uncorrected distance after fine motion correction"): the mock PET photographs the closed-loop
// run, the source is reconstructed and corrected with the strings' measurement; the residual, the
// three detectors and two reconstructions side by side, and the error budget.
#include <cmath>
#include <cstdio>

#include "imaging_run.hpp"
#include "plot.hpp"

namespace petmoco::experiment {
namespace {

using imaging::DetectorKind;
using pet::Reconstruction;

void runFineExperiment(Context& ctx) {
  double duration = ctx.options().duration_s;
  pet::StringGeometryError strings;  // sigma 0.6 mm (docs/imaging.md, "String geometry")
  strings.seed = ctx.options().seed;
  const LabSeries s = runClosedLoop(ctx, strings, &duration);
  const pet::RecordedMotion motion = recordedMotion(s);
  motion.save(ctx.path("fine_motion.csv"));

  pet::FineConfig config;
  config.mock_pet.seed = ctx.options().seed;
  ctx.progress("fine: mock PET, three detectors, two reconstructions");
  const pet::FineResult result = pet::runFine(motion, config);
  writeFineSeries(ctx, result, "fine_residual");

  const pet::FineSeries& paper =
      *result.find(DetectorKind::kTrailEnd, Reconstruction::kRingThenCorrect);
  const pet::FineSeries& ours = *result.find(DetectorKind::kTrailFit, Reconstruction::kPerDot);
  Report& r = ctx.report();
  const std::string m_res =
      "|p_H(t) - p_H(first group)| over every group of four frames (30 fps, 4 free-running "
      "cameras), t from the start";
  r.metric({"fine correction residual, paper's pipeline (trail end, ring then correct)", "mm",
            paper.residual.mean, paper.residual.sd, 0.51, 0.28, m_res});
  r.metric({"fine correction residual, ours (trail fit, per dot)", "mm", ours.residual.mean,
            ours.residual.sd, 0.51, 0.28, m_res});
  r.metric({"residual max, paper's pipeline", "mm", paper.residual.max, NAN, NAN, NAN, m_res});
  r.metric({"residual max, ours", "mm", ours.residual.max, NAN, NAN, NAN, m_res});
  r.metric({"error against the true source, paper's pipeline (RMS)", "mm", paper.error.rms, NAN,
            NAN, NAN, "simulation only: |p_H(t) - true source|"});
  r.metric({"error against the true source, ours (RMS)", "mm", ours.error.rms, NAN, NAN, NAN,
            "simulation only"});
  r.metric({"source motion in the ring frame before correction (mean)", "mm", paper.motion.mean,
            paper.motion.sd, NAN, NAN, "|p_R(t) - p_R(first)|: what coarse compensation left"});
  r.metric({"groups of four frames", "", static_cast<double>(result.groups), NAN, NAN, NAN,
            std::to_string(result.frames) + " frames"});
  r.figure(
      {"Fig. 10: norm of uncorrected distance after fine motion correction over the run; "
       "mean 0.51 mm, SD 0.28 mm",
       plot(ctx, "fine", "fine.png"),
       "This run: the residual over time, the paper's pipeline and ours, with the source's "
       "motion in the ring frame before correction"});
  reportFineTable(ctx, result, "Every detector with every reconstruction, on the same frames");

  // The error budget of both pipelines; and the paper's pipeline with synchronised cameras.
  ctx.progress("fine: error budget, paper's pipeline");
  const std::vector<pet::BudgetTerm> bp = pet::fineErrorBudget(
      motion, config, DetectorKind::kTrailEnd, Reconstruction::kRingThenCorrect);
  reportBudget(ctx, bp, pipelineName(DetectorKind::kTrailEnd, Reconstruction::kRingThenCorrect),
               "fine_budget_paper");
  ctx.progress("fine: error budget, ours");
  const std::vector<pet::BudgetTerm> bo =
      pet::fineErrorBudget(motion, config, DetectorKind::kTrailFit, Reconstruction::kPerDot);
  reportBudget(ctx, bo, pipelineName(DetectorKind::kTrailFit, Reconstruction::kPerDot),
               "fine_budget_ours");
  for (const auto* budget : {&bp, &bo}) {
    const std::string who = budget == &bp ? "paper's pipeline" : "ours";
    for (const pet::BudgetTerm& b : *budget) {
      if (b.name == "all") continue;
      r.metric({"budget, " + who + ": " + b.name + " alone (RMS)", "mm", b.series.residual.rms, NAN,
                NAN, NAN, b.what});
    }
  }
  r.figure(
      {"No figure in the paper (it names the sources: the strings' accuracy, < 0.3 mm over "
       "+-10 mm; 0.1 mm pixels; the 15 ms exposure's trail; synchronisation)",
       plot(ctx, "fine_budget", "fine_budget.png"),
       "This run: the residual's RMS with each source alone, both pipelines"});
  pet::FineConfig sync = config;
  sync.mock_pet.synchronize();
  sync.detectors = {DetectorKind::kTrailEnd};
  sync.reconstructions = {Reconstruction::kRingThenCorrect};
  const pet::FineResult rs = pet::runFine(motion, sync);
  r.metric({"paper's pipeline with synchronised (triggered) cameras", "mm",
            rs.series.front().residual.mean, rs.series.front().residual.sd, 0.51, 0.28,
            "as the first metric, all four cameras exposing together"});

  char buf[400];
  std::snprintf(buf, sizeof buf,
                "Sources of error (docs/imaging.md): string geometry sigma %.2f mm per coordinate "
                "(seed %llu; the host computes with the nominal geometry), 60 counts/mm encoders, "
                "camera %dx%d px at %.2f mm, %.0f fps, %.0f ms exposure, dot FWHM %.1f mm, 8-bit "
                "with noise, camera phases 0/8.3/16.7/25 ms, time-stamp jitter %.1f ms.",
                strings.point_sigma_mm, static_cast<unsigned long long>(strings.seed),
                config.mock_pet.camera.geometry.width_px, config.mock_pet.camera.geometry.height_px,
                config.mock_pet.camera.geometry.pitch_mm,
                config.mock_pet.camera.geometry.frame_rate_hz,
                1e3 * config.mock_pet.camera.geometry.exposure_s,
                config.mock_pet.camera.spot_fwhm_mm, 1e3 * config.mock_pet.sync_jitter_s);
  ctx.note(buf);
  std::snprintf(buf, sizeof buf,
                "Mock PET: %d frames rendered in %.1f s, detected (3 detectors) in %.1f s.",
                result.frames, result.render_s, result.detect_s);
  ctx.note(buf);
}

}  // namespace
}  // namespace petmoco::experiment

PETMOCO_EXPERIMENT(fine,
                   "Fine motion correction with the mock PET: residual, detectors, error budget",
                   0.0, &petmoco::experiment::runFineExperiment)
