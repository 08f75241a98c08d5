// SPDX-License-Identifier: MIT
// predictive: the paper's compensation (equation 1 on the 30-sample moving average) against ours
// (the predictive compensator on the edge-timing Kalman filter) on the same head trajectory, seed
// and robots, each run in its own folder; the two mixed pairings show which part gives what.
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "analysis.hpp"
#include "coarse.hpp"
#include "plot.hpp"

namespace petmoco::experiment {
namespace {

struct Variant {
  const char* folder;
  const char* label;
  app::Estimator estimator;
  app::Ur5Controller law;
};
// The first is the paper's method, the second ours; ratios are first / second.
constexpr Variant kVariants[] = {
    {"paper", "paper: eq. 1 + moving average", app::Estimator::kMovingAverage,
     app::Ur5Controller::kPaperEquation1},
    {"ours", "ours: predictive + Kalman", app::Estimator::kEdgeTimingKalman,
     app::Ur5Controller::kPredictive},
    {"eq1_kalman", "eq. 1 + Kalman", app::Estimator::kEdgeTimingKalman,
     app::Ur5Controller::kPaperEquation1},
    {"predictive_ma", "predictive + moving average", app::Estimator::kMovingAverage,
     app::Ur5Controller::kPredictive},
};
constexpr std::size_t kNumVariants = sizeof kVariants / sizeof kVariants[0];

struct Quantity {
  const char* name;
  const char* unit;
  double paper_published;  ///< the paper's figure for its own controller (NaN: none)
  double (*of)(const CoarseResult&);
};
const Quantity kQuantities[] = {
    {"x-y tracking error, mean", "mm", 5.8,
     [](const CoarseResult& r) { return meanSd(r.exy).mean; }},
    {"x-y tracking error, max", "mm", 14.5, [](const CoarseResult& r) { return maxOf(r.exy); }},
    {"xyz tracking error, mean", "mm", 6.6,
     [](const CoarseResult& r) { return meanSd(r.exyz).mean; }},
    {"xyz tracking error, max", "mm", 15.7, [](const CoarseResult& r) { return maxOf(r.exyz); }},
    {"rotation tracking error, mean", "deg", 1.1,
     [](const CoarseResult& r) { return meanSd(r.erot).mean; }},
    {"rotation tracking error, max", "deg", 3.8,
     [](const CoarseResult& r) { return maxOf(r.erot); }},
    {"lag, typical (median)", "ms", 55.0,
     [](const CoarseResult& r) { return 1e3 * quantile(r.lags_t, 0.5); }},
    {"lag, worst (95th percentile)", "ms", 80.0,
     [](const CoarseResult& r) { return 1e3 * quantile(r.lags_t, 0.95); }},
    {"clearance, minimum", "mm", NAN,
     [](const CoarseResult& r) {
       return r.clearance_mm.empty()
                  ? NAN
                  : *std::min_element(r.clearance_mm.begin(), r.clearance_mm.end());
     }},
    {"x-y error against the plant's truth, mean", "mm", NAN,
     [](const CoarseResult& r) { return meanSd(r.txy).mean; }},
};

std::string fmt(double v, int digits = 2) {
  if (!std::isfinite(v)) return "–";
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

void runPredictive(Context& ctx) {
  double duration = ctx.options().duration_s;
  const motion::Trajectory head = headTrajectory(ctx, &duration);
  std::vector<CoarseResult> results;
  std::vector<std::size_t> stops;
  Report& r = ctx.report();
  for (const Variant& v : kVariants) {
    Options o = ctx.options();
    o.encoder.estimator = v.estimator;
    o.ur5.controller = v.law;
    const std::string dir = ctx.path(v.folder);
    std::filesystem::create_directories(dir);
    Context sub(o, dir, r);
    sub.progress(std::string("predictive: ") + v.label);
    const cosim::LabConfig cfg = labConfig(o, head);
    const LabSeries s = runLab(sub, cfg, duration);
    results.push_back(analyseCoarse(sub, s));
    stops.push_back(s.stops.size());
    for (const std::string& stop : s.stops)
      ctx.note(std::string(v.label) + ": safety stop " + stop);
    ctx.note(std::string(v.label) + " (" + v.folder + "/): " + describeControllers(cfg));
    const std::string png = plot(sub, "coarse", "coarse.png");
    r.figure(
        {"Fig. 8 (the paper's controller on its trajectory)",
         png.empty() ? "" : std::string(v.folder) + "/" + png,
         std::string("This run, ") + v.label + ": head and ring per axis and their differences"});
  }

  Table t;
  t.title =
      "The paper's compensation against ours, same trajectory, seed and robots (t >= 1 s); "
      "ratio = paper method / ours";
  t.header = {"quantity", "unit", "paper (published)"};
  for (const Variant& v : kVariants) t.header.push_back(v.label);
  t.header.push_back("ratio paper / ours");
  for (const Quantity& q : kQuantities) {
    std::vector<std::string> row = {q.name, q.unit, fmt(q.paper_published, 1)};
    for (std::size_t k = 0; k < kNumVariants; ++k) row.push_back(fmt(q.of(results[k])));
    const double paper = q.of(results[0]), ours = q.of(results[1]);
    row.push_back(ours != 0.0 && std::isfinite(paper / ours) ? fmt(paper / ours) : "–");
    t.rows.push_back(row);
    // The numbers as metrics too (report.json, tests): ours beside the paper's published value.
    r.metric({std::string(q.name) + " (paper method)", q.unit, paper, NAN, q.paper_published, NAN,
              kVariants[0].label});
    r.metric({std::string(q.name) + " (ours)", q.unit, ours, NAN, NAN, NAN, kVariants[1].label});
  }
  std::vector<std::string> row = {"safety stops", "", "–"};
  for (std::size_t k = 0; k < kNumVariants; ++k) row.push_back(std::to_string(stops[k]));
  row.push_back("");
  t.rows.push_back(row);
  r.table(t);

  // The goals, said plainly.
  const double ratio = meanSd(results[0].exy).mean / meanSd(results[1].exy).mean;
  const double lag = 1e3 * quantile(results[1].lags_t, 0.5);
  const double clear = kQuantities[8].of(results[1]);
  r.metric({"x-y mean error ratio, paper method / ours", "", ratio, NAN, NAN, NAN, "goal: >= 2"});
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "Goals: mean x-y error paper/ours = %.2f (goal >= 2: %s); typical lag of ours "
                "%.1f ms (goal <= 25 ms: %s); minimum clearance of ours %.1f mm with %zu safety "
                "stops (goal: never violated: %s).",
                ratio, ratio >= 2.0 ? "met" : "NOT met", lag, lag <= 25.0 ? "met" : "NOT met",
                clear, stops[1], clear > 0.0 && stops[1] == 0 ? "met" : "NOT met");
  ctx.note(buf);
  ctx.note("The lag is searched in 0..250 ms: a ring that leads the head shows as 0.");
}

}  // namespace
}  // namespace petmoco::experiment

PETMOCO_EXPERIMENT(predictive,
                   "The paper's equation 1 + moving average against the predictive compensator + "
                   "edge-timing Kalman filter on the replayed head motion",
                   0.0, &petmoco::experiment::runPredictive)
