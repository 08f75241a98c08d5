// SPDX-License-Identifier: MIT
// rtde: the UR5 loop at 125 Hz over the real-time interface (the paper's CB3 path) against 500 Hz
// over RTDE (an e-Series, the register-driven control program), for the paper's compensation
// (coarse: equation 1 + moving average) and ours (predictive + Kalman), on the same head
// trajectory, seed and plant, each run in its own folder.
#include <algorithm>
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
  cosim::RobotInterface ur5_interface;
};
// Pairs: 125 Hz first (the paper's interface), then 500 Hz; ratios are 125 Hz / 500 Hz.
constexpr Variant kVariants[] = {
    {"coarse_125", "coarse, 125 Hz rt", app::Estimator::kMovingAverage,
     app::Ur5Controller::kPaperEquation1, cosim::RobotInterface::kRealTime},
    {"coarse_500", "coarse, 500 Hz rtde", app::Estimator::kMovingAverage,
     app::Ur5Controller::kPaperEquation1, cosim::RobotInterface::kRtde},
    {"predictive_125", "predictive, 125 Hz rt", app::Estimator::kEdgeTimingKalman,
     app::Ur5Controller::kPredictive, cosim::RobotInterface::kRealTime},
    {"predictive_500", "predictive, 500 Hz rtde", app::Estimator::kEdgeTimingKalman,
     app::Ur5Controller::kPredictive, cosim::RobotInterface::kRtde},
};
constexpr std::size_t kNumVariants = sizeof kVariants / sizeof kVariants[0];
const char* const kPairs[] = {"coarse", "predictive"};

struct Quantity {
  const char* name;
  const char* unit;
  double (*of)(const CoarseResult&);
};
const Quantity kQuantities[] = {
    {"x-y tracking error, mean", "mm", [](const CoarseResult& r) { return meanSd(r.exy).mean; }},
    {"x-y tracking error, max", "mm", [](const CoarseResult& r) { return maxOf(r.exy); }},
    {"xyz tracking error, mean", "mm", [](const CoarseResult& r) { return meanSd(r.exyz).mean; }},
    {"xyz tracking error, max", "mm", [](const CoarseResult& r) { return maxOf(r.exyz); }},
    {"rotation tracking error, mean", "deg",
     [](const CoarseResult& r) { return meanSd(r.erot).mean; }},
    {"rotation tracking error, max", "deg", [](const CoarseResult& r) { return maxOf(r.erot); }},
    {"lag, typical (median)", "ms",
     [](const CoarseResult& r) { return 1e3 * quantile(r.lags_t, 0.5); }},
    {"lag, worst (95th percentile)", "ms",
     [](const CoarseResult& r) { return 1e3 * quantile(r.lags_t, 0.95); }},
    {"clearance, minimum", "mm",
     [](const CoarseResult& r) {
       return r.clearance_mm.empty()
                  ? NAN
                  : *std::min_element(r.clearance_mm.begin(), r.clearance_mm.end());
     }},
    {"x-y error against the plant's truth, mean", "mm",
     [](const CoarseResult& r) { return meanSd(r.txy).mean; }},
};

std::string fmt(double v, int digits = 2) {
  if (!std::isfinite(v)) return "–";
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

void runRtde(Context& ctx) {
  double duration = ctx.options().duration_s;
  const motion::Trajectory head = headTrajectory(ctx, &duration);
  std::vector<CoarseResult> results;
  std::vector<std::size_t> stops, cycles;
  Report& r = ctx.report();
  for (const Variant& v : kVariants) {
    Options o = ctx.options();
    o.encoder.estimator = v.estimator;
    o.ur5.controller = v.law;
    o.robot_interface = v.ur5_interface;
    const std::string dir = ctx.path(v.folder);
    std::filesystem::create_directories(dir);
    Context sub(o, dir, r);
    sub.progress(std::string("rtde: ") + v.label);
    const cosim::LabConfig cfg = labConfig(o, head);
    const LabSeries s = runLab(sub, cfg, duration);
    results.push_back(analyseCoarse(sub, s));
    stops.push_back(s.stops.size());
    cycles.push_back(s.ring.size());
    for (const std::string& stop : s.stops)
      ctx.note(std::string(v.label) + ": safety stop " + stop);
    ctx.note(std::string(v.label) + " (" + v.folder + "/): " + describeControllers(cfg) + "; UR5 " +
             cosim::robotInterfaceName(cfg.ur5_interface) + " at " +
             fmt(1.0 / cfg.ur5_robot.period_s, 0) + " Hz, " + std::to_string(s.ring.size()) +
             " loop cycles");
    const std::string png = plot(sub, "coarse", "coarse.png");
    r.figure(
        {"Fig. 8 (the paper's controller on its trajectory)",
         png.empty() ? "" : std::string(v.folder) + "/" + png,
         std::string("This run, ") + v.label + ": head and ring per axis and their differences"});
  }

  Table t;
  t.title =
      "The UR5 loop at 125 Hz (real-time interface, the paper's) against 500 Hz (RTDE), same "
      "trajectory, seed and plant (t >= 1 s); ratio = 125 Hz / 500 Hz";
  t.header = {"quantity", "unit"};
  for (std::size_t k = 0; k < kNumVariants; ++k) {
    t.header.push_back(kVariants[k].label);
    if (k % 2 == 1) t.header.push_back(std::string("ratio ") + kPairs[k / 2] + " 125/500");
  }
  for (const Quantity& q : kQuantities) {
    std::vector<std::string> row = {q.name, q.unit};
    for (std::size_t k = 0; k < kNumVariants; ++k) {
      const double v = q.of(results[k]);
      row.push_back(fmt(v));
      r.metric({std::string(q.name) + " (" + kVariants[k].label + ")", q.unit, v, NAN, NAN, NAN,
                kVariants[k].folder});
      if (k % 2 == 1) {
        const double slow = q.of(results[k - 1]);
        row.push_back(v != 0.0 && std::isfinite(slow / v) ? fmt(slow / v) : "–");
      }
    }
    t.rows.push_back(row);
  }
  std::vector<std::string> srow = {"safety stops", ""}, crow = {"UR5 loop cycles", ""};
  for (std::size_t k = 0; k < kNumVariants; ++k) {
    srow.push_back(std::to_string(stops[k]));
    crow.push_back(std::to_string(cycles[k]));
    r.metric({std::string("UR5 loop cycles (") + kVariants[k].label + ")", "",
              static_cast<double>(cycles[k]), NAN, NAN, NAN, kVariants[k].folder});
    r.metric({std::string("safety stops (") + kVariants[k].label + ")", "",
              static_cast<double>(stops[k]), NAN, NAN, NAN, kVariants[k].folder});
    if (k % 2 == 1) {
      srow.push_back("");
      crow.push_back("");
    }
  }
  t.rows.push_back(srow);
  t.rows.push_back(crow);
  r.table(t);
  ctx.note(
      "The command-to-target delay of the path is two controller cycles (16 ms at 125 Hz, 4 ms "
      "at 500 Hz, docs/ur.md); the predictive compensator's robot model takes the period of its "
      "interface. The lag is searched in 0..250 ms: a ring that leads the head shows as 0.");
}

}  // namespace
}  // namespace petmoco::experiment

PETMOCO_EXPERIMENT(rtde,
                   "The UR5 loop at 125 Hz (real-time interface) against 500 Hz (RTDE), for the "
                   "paper's compensation (coarse) and ours (predictive)",
                   0.0, &petmoco::experiment::runRtde)
