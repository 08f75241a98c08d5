// SPDX-License-Identifier: MIT
// Head pose from markers (the paper's method and its 3-marker equivalents), Euler ZYX, SG.
#include "petmoco/motion/head_pose.hpp"

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "petmoco/error.hpp"
#include "petmoco/filter/savgol.hpp"

namespace petmoco::motion {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadToDeg = 180.0 / kPi;
constexpr double kOvergroundSpeedMmS = 100.0;

struct SetDef {
  HeadMarkerSet set;
  std::array<const char*, 4> names;
  std::size_t count;
};

constexpr std::array<SetDef, 3> kSets = {{
    {HeadMarkerSet::kFourMarker, {"LFHD", "RFHD", "LBHD", "RBHD"}, 4},
    {HeadMarkerSet::kTemplesTop, {"R.Temple", "L.Temple", "Top.Head", ""}, 3},
    {HeadMarkerSet::kTopFrontRear, {"THEA", "FHEA", "RHEA", ""}, 3},
}};

bool hasAll(const MarkerData& d, const SetDef& s) {
  for (std::size_t i = 0; i < s.count; ++i) {
    if (!d.find(s.names[i])) {
      return false;
    }
  }
  return true;
}

// The marker's positions over all frames with gaps filled by linear interpolation (held at the
// ends). Counts the filled samples.
std::vector<Eigen::Vector3d> filledSeries(const MarkerData& d, const std::string& name,
                                          std::size_t& filled) {
  const auto idx = d.find(name);
  if (!idx) {
    throw ConfigError(d.source + ": head motion: marker " + name + " is missing");
  }
  std::vector<Eigen::Vector3d> s(d.frames);
  std::vector<std::size_t> good;
  for (std::size_t f = 0; f < d.frames; ++f) {
    if (d.isValid(f, *idx)) {
      good.push_back(f);
    }
  }
  if (good.empty()) {
    throw ConfigError(d.source + ": head motion: marker " + name + " has no valid sample");
  }
  std::size_t g = 0;
  for (std::size_t f = 0; f < d.frames; ++f) {
    if (d.isValid(f, *idx)) {
      s[f] = d.position(f, *idx);
      continue;
    }
    ++filled;
    while (g + 1 < good.size() && good[g + 1] < f) {
      ++g;
    }
    if (f < good.front()) {
      s[f] = d.position(good.front(), *idx);
    } else if (f > good.back()) {
      s[f] = d.position(good.back(), *idx);
    } else {
      const std::size_t a = good[g];
      const std::size_t b = good[g + 1];
      const double w = static_cast<double>(f - a) / static_cast<double>(b - a);
      s[f] = (1.0 - w) * d.position(a, *idx) + w * d.position(b, *idx);
    }
  }
  return s;
}

// Least-squares line p(t) = a + b·t per axis over the series (t = frame / rate).
struct LineFit {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  Eigen::Vector3d at(double t) const { return a + b * t; }
};

LineFit fitLine(const std::vector<Eigen::Vector3d>& s, double rate_hz) {
  const double n = static_cast<double>(s.size());
  double mt = 0.0;
  Eigen::Vector3d mp = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < s.size(); ++i) {
    mt += static_cast<double>(i) / rate_hz;
    mp += s[i];
  }
  mt /= n;
  mp /= n;
  double stt = 0.0;
  Eigen::Vector3d stp = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double dt = static_cast<double>(i) / rate_hz - mt;
    stt += dt * dt;
    stp += dt * (s[i] - mp);
  }
  LineFit fit;
  fit.b = stt > 0.0 ? Eigen::Vector3d(stp / stt) : Eigen::Vector3d::Zero();
  fit.a = mp - fit.b * mt;
  return fit;
}

double unwrapNear(double angle, double previous) {
  while (angle - previous > kPi) {
    angle -= 2.0 * kPi;
  }
  while (angle - previous < -kPi) {
    angle += 2.0 * kPi;
  }
  return angle;
}

}  // namespace

std::string toString(HeadMarkerSet set) {
  switch (set) {
    case HeadMarkerSet::kFourMarker:
      return "four";
    case HeadMarkerSet::kTemplesTop:
      return "temples-top";
    case HeadMarkerSet::kCustom:
      return "custom";
    case HeadMarkerSet::kTopFrontRear:
      return "top-front-rear";
    case HeadMarkerSet::kAuto:
    default:
      return "auto";
  }
}

std::string toString(Progression progression) {
  switch (progression) {
    case Progression::kNone:
      return "none";
    case Progression::kC7:
      return "c7";
    case Progression::kShoulders:
      return "shoulders";
    case Progression::kHeadCentre:
      return "head";
    case Progression::kMarker:
      return "marker";
    case Progression::kAuto:
    default:
      return "auto";
  }
}

Eigen::Vector3d eulerZyxFromRotation(const Eigen::Matrix3d& r) {
  const double s = std::max(-1.0, std::min(1.0, -r(2, 0)));
  return {std::atan2(r(2, 1), r(2, 2)), std::asin(s), std::atan2(r(1, 0), r(0, 0))};
}

Eigen::Matrix3d rotationFromEulerZyx(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Trajectory computeHeadTrajectory(const MarkerData& d, const HeadPoseOptions& o,
                                 HeadPoseReport* report) {
  const std::string where = d.source + ": head motion: ";
  // Marker set.
  const SetDef* set = nullptr;
  SetDef custom{HeadMarkerSet::kCustom, {"", "", "", ""}, 0};
  if (!o.head_markers.empty() || o.markers == HeadMarkerSet::kCustom) {
    if (o.head_markers.size() != 3 && o.head_markers.size() != 4) {
      throw ConfigError(where +
                        "custom head markers: give 3 (right temple, left temple, midline) "
                        "or 4 (left front, right front, left back, right back), got " +
                        std::to_string(o.head_markers.size()));
    }
    custom.count = o.head_markers.size();
    for (std::size_t i = 0; i < custom.count; ++i) {
      custom.names[i] = o.head_markers[i].c_str();
      if (!d.find(o.head_markers[i])) {
        throw ConfigError(where + "head marker '" + o.head_markers[i] + "' is not in the file");
      }
    }
    set = &custom;
  }
  for (const SetDef& s : kSets) {
    if (set != nullptr) break;
    if (o.markers == HeadMarkerSet::kAuto ? hasAll(d, s) : s.set == o.markers) {
      set = &s;
      break;
    }
  }
  if (set == nullptr) {
    throw ConfigError(where +
                      "no head marker set found (looked for LFHD/RFHD/LBHD/RBHD, "
                      "R.Temple/L.Temple/Top.Head and THEA/FHEA/RHEA)");
  }
  if (!(d.rate_hz > 0.0) || !std::isfinite(d.rate_hz)) {
    throw ConfigError(where + "frame rate " + std::to_string(d.rate_hz) + " must be > 0");
  }
  if (d.frames < static_cast<std::size_t>(o.sg_window)) {
    throw ConfigError(where + std::to_string(d.frames) + " frames, need at least the SG window (" +
                      std::to_string(o.sg_window) + ")");
  }
  HeadPoseReport rep;
  rep.markers = set->set;
  std::vector<std::vector<Eigen::Vector3d>> m;
  for (std::size_t i = 0; i < set->count; ++i) {
    m.push_back(filledSeries(d, set->names[i], rep.gap_samples_filled));
  }
  const std::size_t n = d.frames;
  std::vector<Eigen::Vector3d> centre(n);
  for (std::size_t f = 0; f < n; ++f) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const auto& s : m) {
      sum += s[f];
    }
    centre[f] = sum / static_cast<double>(m.size());
  }

  // Up axis and progression.
  rep.up = o.up != UpAxis::kAuto
               ? o.up
               : (set->set == HeadMarkerSet::kTemplesTop ? UpAxis::kY : UpAxis::kZ);
  const Eigen::Vector3d up =
      rep.up == UpAxis::kY ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
  auto horizontal = [&up](const Eigen::Vector3d& v) -> Eigen::Vector3d {
    return v - v.dot(up) * up;
  };
  rep.progression = o.progression_marker.empty() ? o.progression : Progression::kMarker;
  if (rep.progression == Progression::kMarker) {
    if (o.progression_marker.empty()) {
      throw ConfigError(where + "progression by a marker, but no marker named");
    }
    if (!d.find(o.progression_marker)) {
      throw ConfigError(where + "progression marker '" + o.progression_marker +
                        "' is not in the file");
    }
  }
  if (rep.progression == Progression::kAuto) {
    if (d.find("C7")) {
      rep.progression = Progression::kC7;
    } else if (horizontal(fitLine(centre, d.rate_hz).b).norm() > kOvergroundSpeedMmS) {
      rep.progression =
          d.find("RSHO") && d.find("LSHO") ? Progression::kShoulders : Progression::kHeadCentre;
    } else {
      rep.progression = Progression::kNone;
    }
  }
  LineFit fit;  // zero when there is no progression
  std::size_t ignored = 0;
  switch (rep.progression) {
    case Progression::kC7:
      fit = fitLine(filledSeries(d, "C7", ignored), d.rate_hz);
      break;
    case Progression::kShoulders: {
      const auto r = filledSeries(d, "RSHO", ignored);
      const auto l = filledSeries(d, "LSHO", ignored);
      std::vector<Eigen::Vector3d> mid(n);
      for (std::size_t f = 0; f < n; ++f) {
        mid[f] = 0.5 * (r[f] + l[f]);
      }
      fit = fitLine(mid, d.rate_hz);
      break;
    }
    case Progression::kHeadCentre:
      fit = fitLine(centre, d.rate_hz);
      break;
    case Progression::kMarker:
      fit = fitLine(filledSeries(d, o.progression_marker, ignored), d.rate_hz);
      break;
    case Progression::kNone:
    case Progression::kAuto:
    default:
      fit.b = horizontal(fitLine(centre, d.rate_hz).b);  // only to report the head's drift
      fit.a.setZero();
      break;
  }
  const Eigen::Vector3d drift = horizontal(fit.b);
  rep.progression_speed_mm_s = drift.norm();
  if (rep.progression != Progression::kNone) {
    if (drift.norm() > 1.0) {
      rep.forward_lab = drift.normalized();
    }
  } else {
    fit = LineFit{};
  }
  const Eigen::Vector3d fwd = rep.forward_lab;
  const Eigen::Vector3d left = up.cross(fwd);
  Eigen::Matrix3d loc;  // columns: locomotion x, y, z in lab coordinates
  loc.col(0) = fwd;
  loc.col(1) = left;
  loc.col(2) = up;

  // Head frame per frame, in lab coordinates.
  std::vector<Eigen::Matrix3d> rot(n);
  std::vector<Eigen::Vector3d> pos(n);
  for (std::size_t f = 0; f < n; ++f) {
    Eigen::Vector3d x;
    Eigen::Vector3d y;
    Eigen::Vector3d z;
    const bool four = set->count == 4;
    if (set->set == HeadMarkerSet::kCustom && !four) {
      // Two temples and a midline marker: y = right-to-left temple; the plane through the three
      // has its normal forward (a marker on top) or vertical (a marker at the front or the chin):
      // whichever it is closer to, with its sign forward or up; the third axis completes it.
      const Eigen::Vector3d rt = m[0][f];
      const Eigen::Vector3d lt = m[1][f];
      const Eigen::Vector3d mid = m[2][f];
      y = (lt - rt).normalized();
      Eigen::Vector3d nrm = (lt - rt).cross(mid - rt).normalized();
      if (std::fabs(nrm.dot(up)) > std::fabs(nrm.dot(fwd))) {
        z = nrm.dot(up) < 0 ? Eigen::Vector3d(-nrm) : nrm;
        x = y.cross(z);
      } else {
        x = nrm.dot(fwd) < 0 ? Eigen::Vector3d(-nrm) : nrm;
        z = x.cross(y);
      }
    } else if (four) {
      // Paper: z = normal of the best-fit plane of the 4 markers (positive up), x along
      // (LF + RF) - (LB + RB), projected into the plane so R is a rotation, y = z × x.
      Eigen::Matrix<double, 3, 4> p;
      for (int k = 0; k < 4; ++k) {
        p.col(k) = m[static_cast<std::size_t>(k)][f] - centre[f];
      }
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(p * p.transpose());
      z = eig.eigenvectors().col(0);  // smallest eigenvalue first
      if (z.dot(up) < 0) {
        z = -z;
      }
      x = (m[0][f] + m[1][f]) - (m[2][f] + m[3][f]);
      x = (x - x.dot(z) * z).normalized();
      y = z.cross(x);
    } else if (set->set == HeadMarkerSet::kTemplesTop) {
      // Temples and vertex span a roughly coronal plane: its normal is back-to-front (x, sign
      // forward), y = right-to-left temple, z = x × y.
      const Eigen::Vector3d rt = m[0][f];
      const Eigen::Vector3d lt = m[1][f];
      const Eigen::Vector3d th = m[2][f];
      y = (lt - rt).normalized();
      x = (lt - rt).cross(th - rt).normalized();
      if (x.dot(fwd) < 0) {
        x = -x;
      }
      z = x.cross(y);
    } else {
      // Top, front and rear span the mid-sagittal plane: x = rear-to-front, y = its normal (sign
      // to the left), z = x × y.
      const Eigen::Vector3d th = m[0][f];
      const Eigen::Vector3d fh = m[1][f];
      const Eigen::Vector3d rh = m[2][f];
      x = (fh - rh).normalized();
      y = (fh - rh).cross(th - rh).normalized();
      if (y.dot(left) < 0) {
        y = -y;
      }
      z = x.cross(y);
    }
    Eigen::Matrix3d r_lab;
    r_lab.col(0) = x;
    r_lab.col(1) = y;
    r_lab.col(2) = z;
    rot[f] = loc.transpose() * r_lab;
    pos[f] = loc.transpose() * (centre[f] - fit.at(static_cast<double>(f) / d.rate_hz));
  }
  if (!pos[0].allFinite() || !rot[0].allFinite()) {
    throw ConfigError(where + "head frame undefined at the first frame (coincident markers?)");
  }

  // Start rotation removed, Euler ZYX (unwrapped), zero start.
  std::array<std::vector<double>, 6> raw;
  for (auto& r : raw) {
    r.resize(n);
  }
  rep.start_rotation = rot[0];
  const Eigen::Matrix3d r0t = rot[0].transpose();
  const Eigen::Vector3d p0 = o.zero_start ? pos[0] : Eigen::Vector3d::Zero();
  Eigen::Vector3d previous = Eigen::Vector3d::Zero();
  for (std::size_t f = 0; f < n; ++f) {
    const Eigen::Vector3d p = pos[f] - p0;
    Eigen::Vector3d e = eulerZyxFromRotation(rot[f] * r0t);
    e.x() = unwrapNear(e.x(), previous.x());
    e.z() = unwrapNear(e.z(), previous.z());
    previous = e;
    for (int a = 0; a < 3; ++a) {
      raw[static_cast<std::size_t>(a)][f] = p[a];
      raw[static_cast<std::size_t>(a + 3)][f] = e[a] * kRadToDeg;
    }
  }

  filter::SavgolOptions sg;
  sg.window = o.sg_window;
  sg.order = o.sg_order;
  sg.delta = 1.0 / d.rate_hz;
  sg.mode = filter::SavgolMode::kInterp;
  Trajectory out;
  out.rate_hz = d.rate_hz;
  out.samples.resize(n);
  for (std::size_t a = 0; a < 6; ++a) {
    std::array<std::vector<double>, 3> y;
    for (int k = 0; k < 3; ++k) {
      sg.deriv = k;
      y[static_cast<std::size_t>(k)] = filter::savgolFilter(raw[a], sg);
    }
    for (std::size_t f = 0; f < n; ++f) {
      out.samples[f].pose[a] = y[0][f];
      out.samples[f].velocity[a] = y[1][f];
      out.samples[f].acceleration[a] = y[2][f];
    }
  }
  for (std::size_t f = 0; f < n; ++f) {
    out.samples[f].t = static_cast<double>(f) / d.rate_hz;
    const TrajectorySample& s = out.samples[f];
    for (std::size_t a = 0; a < 6; ++a) {
      if (!std::isfinite(s.pose[a]) || !std::isfinite(s.velocity[a]) ||
          !std::isfinite(s.acceleration[a])) {
        throw ConfigError(where + "the head trajectory is not finite at frame " +
                          std::to_string(d.first_frame + static_cast<long long>(f)) + " (" +
                          kAxisNames[a] + "): marker coordinates out of range or degenerate");
      }
    }
  }
  if (report != nullptr) {
    *report = rep;
  }
  return out;
}

}  // namespace petmoco::motion
