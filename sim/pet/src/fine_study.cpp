// SPDX-License-Identifier: MIT
// Fine-correction experiment logic and its error budget.
#include "petmoco/pet/fine_study.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>

#include "petmoco/error.hpp"
#include "petmoco/imaging/source_reconstruction.hpp"

namespace petmoco::pet {
namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

struct Channel {
  imaging::DetectorKind detector;
  std::array<std::optional<Eigen::Vector2d>, imaging::kNumLasers> previous{};
};

}  // namespace

std::string toString(Reconstruction r) {
  return r == Reconstruction::kRingThenCorrect ? "ring_then_correct" : "per_dot";
}

std::string FineSeries::name() const {
  return std::string(imaging::toString(detector)) + "/" + toString(reconstruction);
}

Stats Stats::of(std::vector<double> v) {
  Stats s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  double sum = 0.0, sum2 = 0.0;
  for (double x : v) {
    sum += x;
    sum2 += x * x;
  }
  const double n = static_cast<double>(v.size());
  s.mean = sum / n;
  s.rms = std::sqrt(sum2 / n);
  s.sd = v.size() > 1 ? std::sqrt(std::max(0.0, (sum2 - n * s.mean * s.mean) / (n - 1.0))) : 0.0;
  std::sort(v.begin(), v.end());
  const auto quantile = [&](double q) {
    const double pos = q * (n - 1.0);
    const auto lo = static_cast<std::size_t>(std::floor(pos));
    const std::size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
  };
  s.median = quantile(0.5);
  s.p95 = quantile(0.95);
  s.max = v.back();
  return s;
}

const FineSeries* FineResult::find(imaging::DetectorKind d, Reconstruction r) const {
  for (const FineSeries& s : series) {
    if (s.detector == d && s.reconstruction == r) return &s;
  }
  return nullptr;
}

FineResult runFine(const RecordedMotion& motion, const FineConfig& config) {
  config.mock_pet.validate();
  if (motion.truth.empty()) throw ConfigError("fine: the motion has no truth samples");
  if (!config.measured_is_truth && motion.measured.empty()) {
    throw ConfigError("fine: the motion has no measured samples");
  }
  if (config.detectors.empty() || config.reconstructions.empty()) {
    throw ConfigError("fine: need at least one detector and one reconstruction");
  }
  const imaging::PoseTrack& measured = config.measured_is_truth ? motion.truth : motion.measured;
  std::int64_t t0 = std::max(motion.truth.frontTime(), measured.frontTime());
  std::int64_t t1 = std::min(motion.truth.backTime(), measured.backTime());
  if (config.end_s > config.start_s) {
    t0 = std::max(t0, static_cast<std::int64_t>(std::llround(config.start_s * 1e9)));
    t1 = std::min(t1, static_cast<std::int64_t>(std::llround(config.end_s * 1e9)));
  }
  // Keep every time stamp inside the measured track at the end (it would clamp the pose); before
  // the start the clamped first pose is right: everything rests there.
  const auto margin = static_cast<std::int64_t>(std::llround(
      (std::abs(config.mock_pet.sync_offset_s) + 6.0 * config.mock_pet.sync_jitter_s) * 1e9));
  if (!std::isfinite(config.rest_before_s) || config.rest_before_s < 0.0 ||
      config.rest_before_s > 60.0) {
    throw ConfigError("fine: rest_before_s must be in [0, 60] s");
  }
  const std::int64_t motion_start = t0;
  t0 -= static_cast<std::int64_t>(std::llround(config.rest_before_s * 1e9));
  t1 -= margin;

  FineResult result;
  std::vector<Channel> channels;
  for (imaging::DetectorKind d : config.detectors) channels.push_back(Channel{d, {}});
  for (imaging::DetectorKind d : config.detectors) {
    for (Reconstruction r : config.reconstructions) {
      FineSeries s;
      s.detector = d;
      s.reconstruction = r;
      result.series.push_back(s);
    }
  }
  // Detections waiting for their group: frame index -> per channel, per camera.
  using Slot = std::array<std::optional<imaging::SpotDetection>, imaging::kNumLasers>;
  std::map<std::int64_t, std::vector<Slot>> pending;
  std::map<std::int64_t, int> arrived;
  std::vector<std::optional<Eigen::Vector3d>> first_helmet(result.series.size());
  std::vector<std::optional<Eigen::Vector3d>> first_ring(result.series.size());
  const Eigen::Vector3d true_source = config.mock_pet.optics.source_helmet_mm;

  const auto finishGroup = [&](std::int64_t k) {
    const std::vector<Slot>& slots = pending[k];
    ++result.groups;
    std::size_t series_index = 0;
    for (std::size_t c = 0; c < channels.size(); ++c) {
      for (Reconstruction r : config.reconstructions) {
        FineSeries& s = result.series[series_index];
        FineSample sample;
        bool all = true;
        imaging::ScreenPoints xy;
        std::array<kin::Pose, imaging::kNumLasers> poses;
        double t_sum = 0.0;
        for (std::size_t i = 0; i < imaging::kNumLasers; ++i) {
          const auto& d = slots[c][i];
          if (!d || !d->ok) {
            all = false;
            break;
          }
          xy[i] = d->xy_mm;
          poses[i] = measured.at(d->t_ns);
          t_sum += static_cast<double>(d->t_ns);
        }
        if (all) {
          const double t_group = t_sum / imaging::kNumLasers;
          sample.t_s = t_group * 1e-9;
          sample.at_rest = t_group < static_cast<double>(motion_start);
          const imaging::SourceEstimate ring = imaging::reconstructSource(config.host_optics, xy);
          imaging::SourceEstimate helmet;
          if (r == Reconstruction::kRingThenCorrect) {
            helmet = ring;
            helmet.p_mm = imaging::toHelmet(
                measured.at(static_cast<std::int64_t>(std::llround(t_group))), ring.p_mm);
          } else {
            helmet = imaging::reconstructSourceInHelmet(config.host_optics, xy, poses);
          }
          sample.ok = ring.ok && helmet.ok;
          if (sample.ok) {
            if (!first_helmet[series_index]) {
              first_helmet[series_index] = helmet.p_mm;
              first_ring[series_index] = ring.p_mm;
            }
            sample.p_helmet_mm = helmet.p_mm;
            sample.residual_mm = (helmet.p_mm - *first_helmet[series_index]).norm();
            sample.error_mm = (helmet.p_mm - true_source).norm();
            sample.motion_mm = (ring.p_mm - *first_ring[series_index]).norm();
            sample.gap_mm = helmet.gap_mm;
          }
        }
        if (!sample.ok) ++s.missing;
        s.samples.push_back(sample);
        ++series_index;
      }
    }
    pending.erase(k);
    arrived.erase(k);
  };

  MockPet pet(config.mock_pet, motion.truth);
  auto render_start = Clock::now();
  double detect_s = 0.0;
  pet.run(t0, t1, [&](const imaging::Frame& frame, const FrameTruth&) {
    ++result.frames;
    const auto detect_start = Clock::now();
    std::vector<Slot>& slots = pending[frame.index];
    if (slots.empty()) slots.resize(channels.size());
    const auto cam = static_cast<std::size_t>(frame.camera);
    for (std::size_t c = 0; c < channels.size(); ++c) {
      const imaging::SpotDetection d = imaging::detectSpot(
          frame, channels[c].detector, config.detector_options, channels[c].previous[cam]);
      if (d.ok) channels[c].previous[cam] = d.xy_mm;
      slots[c][cam] = d;
    }
    detect_s += seconds(Clock::now() - detect_start);
    if (++arrived[frame.index] == imaging::kNumLasers) finishGroup(frame.index);
  });
  result.detect_s = detect_s;
  result.render_s = seconds(Clock::now() - render_start) - detect_s;
  for (FineSeries& s : result.series) {
    std::vector<double> res, err, mot;
    for (const FineSample& x : s.samples) {
      if (!x.ok || x.at_rest) continue;
      res.push_back(x.residual_mm);
      err.push_back(x.error_mm);
      mot.push_back(x.motion_mm);
    }
    s.residual = Stats::of(res);
    s.error = Stats::of(err);
    s.motion = Stats::of(mot);
  }
  return result;
}

void makeCameraIdeal(FineConfig& c) {
  c.mock_pet.camera.geometry.exposure_s = 0.0;
  c.mock_pet.camera.quantize = false;
  c.mock_pet.camera.noise = false;
  c.mock_pet.camera.geometry.pitch_mm *= 0.25;
  c.mock_pet.camera.geometry.width_px *= 4;
  c.mock_pet.camera.geometry.height_px *= 4;
  c.detector_options.whole_pixels = false;
}

void makeTimingIdeal(FineConfig& c) {
  c.mock_pet.synchronize();
  c.mock_pet.sync_offset_s = 0.0;
  c.mock_pet.sync_jitter_s = 0.0;
}

std::vector<BudgetTerm> fineErrorBudget(const RecordedMotion& motion, const FineConfig& all_on,
                                        imaging::DetectorKind detector,
                                        Reconstruction reconstruction) {
  FineConfig base = all_on;
  base.detectors = {detector};
  base.reconstructions = {reconstruction};
  const auto idealCamera = makeCameraIdeal;
  const auto idealTiming = makeTimingIdeal;
  std::vector<BudgetTerm> terms;
  const auto run = [&](const std::string& name, const std::string& what, const FineConfig& c) {
    FineResult r = runFine(motion, c);
    terms.push_back(BudgetTerm{name, what, r.series.front()});
  };
  run("all", "every source of error as configured", base);
  {
    FineConfig c = base;
    idealCamera(c);
    idealTiming(c);
    run("strings", "the encoder-measured pose (string geometry, encoder quantisation, chain)", c);
  }
  {
    FineConfig c = base;
    c.measured_is_truth = true;
    c.mock_pet.camera.geometry.exposure_s = 0.0;
    idealTiming(c);
    run("camera quantisation", "pixels, integer values, noise (a still dot)", c);
  }
  {
    FineConfig c = base;
    c.measured_is_truth = true;
    const double exposure = c.mock_pet.camera.geometry.exposure_s;
    idealCamera(c);
    c.mock_pet.camera.geometry.exposure_s = exposure;
    idealTiming(c);
    run("trail detection", "the exposure's motion trail and the detector's reading of it", c);
  }
  {
    FineConfig c = base;
    c.measured_is_truth = true;
    idealCamera(c);
    run("timing", "time-stamp offset and jitter, free-running camera phases", c);
  }
  {
    FineConfig c = base;
    c.measured_is_truth = true;
    idealCamera(c);
    idealTiming(c);
    run("none", "nothing (the pipeline alone)", c);
  }
  return terms;
}

}  // namespace petmoco::pet
