// SPDX-License-Identifier: MIT
// pet: beyond the paper, list-mode PET event correction. A point and a line source fixed in the
// head emit while the closed-loop run moves it; every line of response is moved into the head
// frame with the strings' measurement at its time; MLEM images of the static head, the moving
// head uncorrected and corrected, with their FWHM.
#include <cmath>
#include <cstdio>

#include "imaging_run.hpp"
#include "petmoco/app/run_log.hpp"
#include "petmoco/pet/pet_study.hpp"
#include "plot.hpp"

namespace petmoco::experiment {
namespace {

/// The central slices through the point source of one image: xy at its z, xz at its y.
void writeSlices(Context& ctx, const pet::PetImage& img, const Eigen::Vector3d& at) {
  const imaging::VoxelGrid& g = img.volume.grid;
  const Eigen::Vector3d lo = g.lowerCorner();
  const int k =
      std::clamp(static_cast<int>(std::floor((at.z() - lo.z()) / g.voxel_mm)), 0, g.nz - 1);
  const int j =
      std::clamp(static_cast<int>(std::floor((at.y() - lo.y()) / g.voxel_mm)), 0, g.ny - 1);
  for (const char* plane : {"xy", "xz"}) {
    const bool xy = plane[1] == 'y';
    const int rows = xy ? g.ny : g.nz;
    std::string header;
    for (int i = 0; i < g.nx; ++i) header += (i ? ",c" : "c") + std::to_string(i);
    app::CsvFile f(ctx.path("pet_" + img.name + "_" + plane + ".csv"), header);
    for (int r = 0; r < rows; ++r) {
      std::string line;
      for (int i = 0; i < g.nx; ++i) {
        char buf[32];
        std::snprintf(buf, sizeof buf, i ? ",%.5g" : "%.5g",
                      xy ? img.volume.at(i, r, k) : img.volume.at(i, j, r));
        line += buf;
      }
      f.row("%s", line.c_str());
    }
    f.close();
  }
}

/// The point source's brightest voxel (where its FWHM profiles cross) per detected event: a
/// smeared image spreads the same counts over more voxels, so its peak is lower. NaN if the FWHM
/// found no peak.
double peakPerEvent(const pet::PetImage& img) {
  const imaging::VoxelGrid& g = img.volume.grid;
  const Eigen::Vector3d u = (img.point.peak_mm - g.lowerCorner()) / g.voxel_mm;
  if (!u.allFinite() || img.events == 0) return NAN;
  const auto cell = [](double v, int n) {
    return std::clamp(static_cast<int>(std::floor(std::clamp(v, 0.0, 1e6))), 0, n - 1);
  };
  return img.volume.at(cell(u.x(), g.nx), cell(u.y(), g.ny), cell(u.z(), g.nz)) /
         static_cast<double>(img.events);
}

void runPetExperiment(Context& ctx) {
  double duration = ctx.options().duration_s;
  pet::StringGeometryError strings;
  strings.seed = ctx.options().seed;
  const LabSeries s = runClosedLoop(ctx, strings, &duration);
  const pet::RecordedMotion motion = recordedMotion(s);

  pet::PetStudyConfig config;
  config.events.seed = ctx.options().seed;
  // About 2e5 detected events whatever the duration (a central source is seen at both ends ~48 %
  // of the time): enough for 0.5 mm voxels, and the same statistics for a short run, quick enough
  // for CI. The shipped 15 s trajectory: 2.8e4 decays/s.
  config.events.decays_per_s = std::clamp(4.2e5 / std::max(duration, 1.0), 2e3, 2e5);
  ctx.progress("pet: events, correction, three MLEM reconstructions");
  const pet::PetStudyResult res = pet::runPet(motion, config);
  const Eigen::Vector3d point = config.events.points.front().center_helmet_mm;
  {
    app::CsvFile f(ctx.path("pet_grid.csv"),
                   "nx,ny,nz,voxel_mm,x0_mm,y0_mm,z0_mm,point_x_mm,point_y_mm,point_z_mm");
    const imaging::VoxelGrid& g = config.grid;
    const Eigen::Vector3d lo = g.lowerCorner();
    f.row("%d,%d,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f", g.nx, g.ny, g.nz, g.voxel_mm, lo.x(),
          lo.y(), lo.z(), point.x(), point.y(), point.z());
    f.close();
  }
  for (const pet::PetImage* img : {&res.static_image, &res.uncorrected, &res.corrected}) {
    writeSlices(ctx, *img, point);
  }
  Report& r = ctx.report();
  Table t;
  t.title = "Point-source FWHM (x, y, z) and line-source transverse FWHM (x, y), mm";
  t.header = {"image", "events", "point x", "point y", "point z", "line x", "line y", "MLEM (s)"};
  for (const pet::PetImage* img : {&res.static_image, &res.uncorrected, &res.corrected}) {
    const auto f = [](double v) { return formatValue(v, NAN, 2); };
    t.rows.push_back({img->name, std::to_string(img->events), f(img->point.x), f(img->point.y),
                      f(img->point.z), f(img->line.x), f(img->line.y),
                      formatValue(img->reconstruction_s, NAN, 1)});
  }
  r.table(t);
  const char* axes[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    const auto get = [a](const imaging::Fwhm3& f) { return a == 0 ? f.x : a == 1 ? f.y : f.z; };
    const std::string ax = axes[a];
    r.metric({"point FWHM " + ax + ", static", "mm", get(res.static_image.point), NAN, NAN, NAN,
              "MLEM 10 iterations, 0.5 mm voxels; profile through the peak, 3x3 summed"});
    r.metric({"point FWHM " + ax + ", uncorrected", "mm", get(res.uncorrected.point), NAN, NAN, NAN,
              ""});
    r.metric(
        {"point FWHM " + ax + ", corrected", "mm", get(res.corrected.point), NAN, NAN, NAN, ""});
    r.metric({"point FWHM " + ax + ", corrected / static", "",
              get(res.corrected.point) / get(res.static_image.point), NAN, NAN, NAN,
              "goal: within 10 % (0.9 .. 1.1)"});
  }
  for (int a = 0; a < 2; ++a) {
    const auto get = [a](const imaging::Fwhm3& f) { return a == 0 ? f.x : f.y; };
    const std::string ax = axes[a];
    r.metric({"line FWHM " + ax + ", static / uncorrected / corrected", "mm",
              get(res.corrected.line), NAN, NAN, NAN,
              "corrected shown; static " + formatValue(get(res.static_image.line), NAN, 2) +
                  ", uncorrected " + formatValue(get(res.uncorrected.line), NAN, 2)});
  }
  const double peak_static = peakPerEvent(res.static_image);
  r.metric({"point peak per event, uncorrected / static", "",
            peakPerEvent(res.uncorrected) / peak_static, NAN, NAN, NAN,
            "the brightest voxel of the point source per detected event: below 1 when smeared"});
  r.metric({"point peak per event, corrected / static", "",
            peakPerEvent(res.corrected) / peak_static, NAN, NAN, NAN, ""});
  const Eigen::Vector2d line_xy = config.events.lines.front().a_helmet_mm.head<2>();
  for (const pet::PetImage* img : {&res.static_image, &res.corrected}) {
    r.metric({"line source's peak from its true (x, y), " + img->name, "mm",
              (img->line.peak_mm.head<2>() - line_xy).norm(), NAN, NAN, NAN,
              "where the line's profiles were taken (a check that they are the line's)"});
  }
  r.metric({"LOR events corrected per second (this run)", "1/s", res.correction_events_per_s, NAN,
            NAN, NAN,
            "wall clock of LorCorrector::correct over the run's events; bench/imaging measures it "
            "alone"});
  r.figure({"No figure in the paper (PET reconstruction is its future work)",
            plot(ctx, "pet", "pet.png"),
            "This run: central slices (xy through the point source, xz) of the static, "
            "uncorrected and corrected images"});
  char buf[300];
  std::snprintf(
      buf, sizeof buf,
      "Scanner: %d crystals per ring at %.0f mm radius (pitch %.2f mm), %d rings of %.1f mm; "
      "%.3g decays/s over %.1f s; non-collinearity %.1f deg FWHM; crystal faces sampled; "
      "string geometry sigma %.2f mm.",
      config.events.scanner.crystals_per_ring, config.events.scanner.radius_mm,
      config.events.scanner.transaxialPitchMm(), config.events.scanner.rings,
      config.events.scanner.axial_pitch_mm, config.events.decays_per_s, res.duration_s,
      config.events.noncollinearity_fwhm_deg, strings.point_sigma_mm);
  ctx.note(buf);
}

}  // namespace
}  // namespace petmoco::experiment

PETMOCO_EXPERIMENT(
    pet,
    "List-mode PET: events corrected with the strings' pose, FWHM static/uncorrected/corrected",
    0.0, &petmoco::experiment::runPetExperiment)
