// SPDX-License-Identifier: MIT
// Short versions of the imaging experiments (fine, calibration, pet) on the model firmware,
// checked against what follows from their models: the pipeline without any source of error is
// exact; the per-dot reconstruction does not see the cameras' phases and so beats the paper's,
// which also improves once the cameras are triggered together; a sub-pixel fit of a still dot is
// far below the pixel; calibration brings the string-length residual to the encoders'
// quantisation, the geometry nearer the plant's truth and the fine residual under the issue's
// 0.2 mm goal; corrected PET images keep the static resolution while the uncorrected one smears.
// The firmware plays no part in the imaging beyond the lab run, which experiment_test.cpp runs
// on both.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "experiment.hpp"
#include "report.hpp"

namespace petmoco::experiment {
namespace {

Report runImaging(const std::string& name, double duration_s) {
  Options o;
  o.duration_s = duration_s;
  o.plots = false;
  o.progress = false;
  o.out_dir = std::string(PETMOCO_TEST_OUT) + "/imaging";
  const std::string dir = o.out_dir + "/" + name;
  std::filesystem::create_directories(dir);
  Report report;
  report.begin(name, "", "", name);
  Context ctx(o, dir, report);
  for (const Experiment& e : registry()) {
    if (e.name == name) e.run(ctx);
  }
  return report;
}

TEST(ImagingExperiments, FineIsExactWithoutErrorsAndPerDotBeatsTheRingFirstReconstruction) {
  const Report r = runImaging("fine", 3.0);
  const std::string dir = std::string(PETMOCO_TEST_OUT) + "/imaging/fine/";
  for (const char* f : {"fine_residual.csv", "fine_budget_paper.csv", "fine_budget_ours.csv",
                        "fine_motion.csv", "encoder.csv"}) {
    EXPECT_GT(std::filesystem::file_size(dir + f), 100u) << f;
  }
  const double paper =
      r.value("fine", "fine correction residual, paper's pipeline (trail end, ring then correct)");
  const double ours = r.value("fine", "fine correction residual, ours (trail fit, per dot)");
  const double synced = r.value("fine", "paper's pipeline with synchronised (triggered) cameras");
  ASSERT_TRUE(std::isfinite(paper) && std::isfinite(ours) && std::isfinite(synced));
  // The coarse stage leaves millimetres of motion for the fine stage to correct.
  EXPECT_GT(r.value("fine", "source motion in the ring frame before correction (mean)"), 1.0);
  // Nothing on: the pipeline alone (closest point of two lines, exact poses) is exact to float
  // and interpolation error.
  EXPECT_LT(r.value("fine", "budget, paper's pipeline: none alone (RMS)"), 0.01);
  EXPECT_LT(r.value("fine", "budget, ours: none alone (RMS)"), 0.01);
  // Free-running phases of up to 25 ms at head speeds of tens of mm/s cost the paper's
  // reconstruction (one pose for four dots) far more than the per-dot one.
  EXPECT_LT(ours, paper);
  EXPECT_LT(synced, paper);
  EXPECT_LT(r.value("fine", "budget, ours: timing alone (RMS)"),
            r.value("fine", "budget, paper's pipeline: timing alone (RMS)"));
  // A still dot fitted with real-valued pixels: a tenth of the 0.1 mm pixel at most.
  EXPECT_LT(r.value("fine", "budget, ours: camera quantisation alone (RMS)"), 0.01);
}

TEST(ImagingExperiments, CalibrationReachesTheQuantisationFloorAndTheGoal) {
  // 3 s: the minimum of 30 still poses (48 s of calibration motion) and 3 s of fine with each
  // geometry.
  const Report r = runImaging("calibration", 3.0);
  EXPECT_EQ(r.value("calibration", "poses used"), 30.0);
  const double before = r.value("calibration", "string length residual RMS, nominal geometry");
  const double after = r.value("calibration", "string length residual RMS, calibrated");
  // A sigma 0.5 mm perturbation shows as about 0.1 mm of length error; the calibrated lengths
  // agree to the counts' quantisation, (1/60)/sqrt(12) = 0.0048 mm, within a factor of two.
  EXPECT_GT(before, 0.03);
  EXPECT_LT(after, 2.0 * 0.0048);
  EXPECT_LT(r.value("calibration", "FK position error against the robots, calibrated"),
            r.value("calibration", "FK position error against the robots, nominal"));
  EXPECT_LT(r.value("calibration", "largest point error against the plant's truth, calibrated"),
            r.value("calibration", "largest point error against the plant's truth, nominal"));
  EXPECT_LT(r.value("calibration", "fine residual, strings alone, calibrated geometry"),
            r.value("calibration", "fine residual, strings alone, nominal geometry"));
  // The goal.
  EXPECT_LE(r.value("calibration", "fine residual, ours, calibrated geometry"), 0.2);
  const std::string dir = std::string(PETMOCO_TEST_OUT) + "/imaging/calibration/";
  for (const char* f :
       {"calibration_log.csv", "calibration_report.md", "calibration_report.json", "calibrated.cfg",
        "calibration_fine_nominal.csv", "calibration_fine_calibrated.csv"}) {
    EXPECT_GT(std::filesystem::file_size(dir + f), 100u) << f;
  }
}

TEST(ImagingExperiments, PetCorrectionKeepsTheStaticResolution) {
  const Report r = runImaging("pet", 3.0);
  for (const char* axis : {"x", "y", "z"}) {
    const double ratio = r.value("pet", std::string("point FWHM ") + axis + ", corrected / static");
    EXPECT_NEAR(ratio, 1.0, 0.1) << axis;
  }
  // Smeared without correction: the coarse stage leaves millimetres of motion (fine: > 1 mm
  // mean), so the point's counts spread over more voxels and its peak drops. (Its FWHM need not
  // grow over a short run: where the head dwells at a turning point the smear has a sharp peak
  // of its own.)
  EXPECT_LT(r.value("pet", "point peak per event, uncorrected / static"), 0.75);
  // The line's profiles are the line's, not the brighter point's 11.4 mm away.
  EXPECT_LT(r.value("pet", "line source's peak from its true (x, y), static"), 1.0);
  EXPECT_LT(r.value("pet", "line source's peak from its true (x, y), corrected"), 1.0);
  const std::string dir = std::string(PETMOCO_TEST_OUT) + "/imaging/pet/";
  for (const char* f :
       {"pet_grid.csv", "pet_static_xy.csv", "pet_uncorrected_xz.csv", "pet_corrected_xy.csv"}) {
    EXPECT_GT(std::filesystem::file_size(dir + f), 100u) << f;
  }
}

}  // namespace
}  // namespace petmoco::experiment
