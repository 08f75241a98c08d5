// SPDX-License-Identifier: MIT
// Shared parts of the imaging experiments.
#include "imaging_run.hpp"

#include <cmath>
#include <cstdio>

#include "petmoco/app/run_log.hpp"

namespace petmoco::experiment {

pet::RecordedMotion recordedMotion(const LabSeries& s) {
  pet::RecordedMotion m;
  m.truth.reserve(s.t.size());
  m.measured.reserve(s.t.size());
  std::int64_t last = -1;
  for (std::size_t i = 0; i < s.t.size(); ++i) {
    const auto t_ns = static_cast<std::int64_t>(std::llround(s.t[i] * 1e9));
    if (t_ns <= last) continue;
    last = t_ns;
    m.truth.push(t_ns, s.truth[i]);
    if (s.fk_ok[i]) m.measured.push(t_ns, s.fk[i]);
  }
  return m;
}

LabSeries runClosedLoop(Context& ctx, const pet::StringGeometryError& error, double* duration_s,
                        const kin::StringPlatform* host_geometry) {
  const motion::Trajectory head = headTrajectory(ctx, duration_s);
  cosim::LabConfig cfg = labConfig(ctx.options(), head);
  const kin::StringPlatform nominal = cfg.platform;
  cfg.plant_platform = pet::perturbGeometry(nominal, error);
  if (host_geometry != nullptr) cfg.platform = *host_geometry;
  return runLab(ctx, cfg, *duration_s);
}

std::string pipelineName(imaging::DetectorKind d, pet::Reconstruction r) {
  return std::string(imaging::toString(d)) + " + " + pet::toString(r);
}

void writeFineSeries(Context& ctx, const pet::FineResult& result, const std::string& stem) {
  std::string header = "t_s,motion_mm";
  for (const pet::FineSeries& s : result.series) {
    header += "," + std::string(imaging::toString(s.detector)) + "_" +
              pet::toString(s.reconstruction) + "_mm";
  }
  app::CsvFile f(ctx.path(stem + ".csv"), header);
  const std::size_t n = result.series.empty() ? 0 : result.series.front().samples.size();
  for (std::size_t k = 0; k < n; ++k) {
    const pet::FineSample& first = result.series.front().samples[k];
    std::string line;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.6f,%.5f", first.t_s, first.ok ? first.motion_mm : NAN);
    line += buf;
    for (const pet::FineSeries& s : result.series) {
      const pet::FineSample& x = s.samples[k];
      std::snprintf(buf, sizeof buf, ",%.5f", x.ok ? x.residual_mm : NAN);
      line += buf;
    }
    f.row("%s", line.c_str());
  }
  f.close();
}

void reportFineTable(Context& ctx, const pet::FineResult& result, const std::string& title) {
  Table t;
  t.title = title;
  t.header = {"detector",
              "reconstruction",
              "residual mean ± SD (mm)",
              "95th pct (mm)",
              "max (mm)",
              "error vs truth, mean (mm)",
              "groups without result"};
  for (const pet::FineSeries& s : result.series) {
    t.rows.push_back({std::string(imaging::toString(s.detector)), pet::toString(s.reconstruction),
                      formatValue(s.residual.mean, s.residual.sd, 3),
                      formatValue(s.residual.p95, NAN, 3), formatValue(s.residual.max, NAN, 3),
                      formatValue(s.error.mean, NAN, 3), std::to_string(s.missing)});
  }
  ctx.report().table(t);
}

void reportBudget(Context& ctx, const std::vector<pet::BudgetTerm>& budget,
                  const std::string& pipeline, const std::string& stem) {
  Table t;
  t.title = "Error budget, " + pipeline + ": each source alone (the others switched off)";
  t.header = {"term",     "what is on", "residual mean ± SD (mm)",
              "RMS (mm)", "max (mm)",   "error vs truth, RMS (mm)"};
  app::CsvFile f(ctx.path(stem + ".csv"), "term,mean_mm,sd_mm,rms_mm,max_mm,error_rms_mm");
  double rss = 0.0;
  for (const pet::BudgetTerm& b : budget) {
    const pet::Stats& r = b.series.residual;
    t.rows.push_back({b.name, b.what, formatValue(r.mean, r.sd, 3), formatValue(r.rms, NAN, 3),
                      formatValue(r.max, NAN, 3), formatValue(b.series.error.rms, NAN, 3)});
    f.row("%s,%.5f,%.5f,%.5f,%.5f,%.5f", b.name.c_str(), r.mean, r.sd, r.rms, r.max,
          b.series.error.rms);
    if (b.name != "all" && b.name != "none") rss += r.rms * r.rms;
  }
  f.close();
  t.rows.push_back({"root sum of squares of the four terms", "", "",
                    formatValue(std::sqrt(rss), NAN, 3), "", ""});
  ctx.report().table(t);
}

}  // namespace petmoco::experiment
