// SPDX-License-Identifier: MIT
// The head-pose method on synthetic rigid heads with known motion and on the shared recordings.
#include "petmoco/motion/head_pose.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "petmoco/error.hpp"

namespace {

using petmoco::motion::computeHeadTrajectory;
using petmoco::motion::eulerZyxFromRotation;
using petmoco::motion::HeadMarkerSet;
using petmoco::motion::HeadPoseOptions;
using petmoco::motion::HeadPoseReport;
using petmoco::motion::MarkerData;
using petmoco::motion::Progression;
using petmoco::motion::rotationFromEulerZyx;
using petmoco::motion::Trajectory;
using petmoco::motion::UpAxis;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180.0 / kPi;
const std::string kShared = std::string(PETMOCO_SHARED_DATA_DIR) + "/mocap/";

// Rz(yaw)·Ry(pitch)·Rx(roll) written out by hand.
Eigen::Matrix3d handZyx(double roll, double pitch, double yaw) {
  const double cr = std::cos(roll), sr = std::sin(roll);
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  Eigen::Matrix3d r;
  r << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
      -sp, cp * sr, cp * cr;
  return r;
}

TEST(EulerZyx, MatchesHandWrittenRzRyRxAndRoundTrips) {
  const double cases[][3] = {
      {0.1, -0.2, 0.3}, {-1.2, 0.7, 2.9}, {0.0, 1.5, -3.0}, {3.1, -1.4, 0.2}};
  for (const auto& c : cases) {
    const Eigen::Matrix3d r = rotationFromEulerZyx({c[0], c[1], c[2]});
    EXPECT_TRUE(r.isApprox(handZyx(c[0], c[1], c[2]), 1e-14));
    const Eigen::Vector3d e = eulerZyxFromRotation(r);
    EXPECT_NEAR(e.x(), c[0], 1e-12);
    EXPECT_NEAR(e.y(), c[1], 1e-12);
    EXPECT_NEAR(e.z(), c[2], 1e-12);
  }
}

// A rigid head with known motion, in the locomotion frame: centre offset osc(t) (mm) and Euler
// ZYX angles ang(t) (rad), all zero at t = 0.
struct Motion {
  static Eigen::Vector3d osc(double t) {
    return {10 * std::sin(2 * kPi * 0.5 * t), 20 * std::sin(2 * kPi * 0.3 * t),
            15 * std::sin(2 * kPi * 0.8 * t)};
  }
  static Eigen::Vector3d oscD1(double t) {
    return {10 * 2 * kPi * 0.5 * std::cos(2 * kPi * 0.5 * t),
            20 * 2 * kPi * 0.3 * std::cos(2 * kPi * 0.3 * t),
            15 * 2 * kPi * 0.8 * std::cos(2 * kPi * 0.8 * t)};
  }
  static Eigen::Vector3d oscD2(double t) {
    const double w1 = 2 * kPi * 0.5, w2 = 2 * kPi * 0.3, w3 = 2 * kPi * 0.8;
    return {-10 * w1 * w1 * std::sin(w1 * t), -20 * w2 * w2 * std::sin(w2 * t),
            -15 * w3 * w3 * std::sin(w3 * t)};
  }
  static Eigen::Vector3d ang(double t) {
    return {0.05 * std::sin(2 * kPi * 0.5 * t), 0.08 * std::sin(2 * kPi * 0.4 * t),
            0.06 * (1 - std::cos(2 * kPi * 0.3 * t))};
  }
  static Eigen::Vector3d angD1(double t) {
    return {0.05 * 2 * kPi * 0.5 * std::cos(2 * kPi * 0.5 * t),
            0.08 * 2 * kPi * 0.4 * std::cos(2 * kPi * 0.4 * t),
            0.06 * 2 * kPi * 0.3 * std::sin(2 * kPi * 0.3 * t)};
  }
};

struct Scene {
  Eigen::Matrix3d loc;            // locomotion axes (columns) in lab coordinates
  Eigen::Vector3d body_velocity;  // lab mm/s of the trunk
  std::vector<std::string> head_labels;
  std::vector<Eigen::Vector3d> head_points;  // in the head body frame, zero mean
  std::vector<std::string> trunk_labels;     // moved rigidly with the trunk (no rotation)
  std::vector<Eigen::Vector3d> trunk_points;
  Eigen::Matrix3d mount;  // fixed rotation of the marker cluster on the head
};

MarkerData makeMarkers(const Scene& s, double rate, std::size_t frames) {
  MarkerData d;
  d.source = "synthetic";
  d.rate_hz = rate;
  d.frames = frames;
  d.labels = s.head_labels;
  d.labels.insert(d.labels.end(), s.trunk_labels.begin(), s.trunk_labels.end());
  const Eigen::Vector3d trunk0(1000, 200, 1400);
  const Eigen::Vector3d head_offset(60, 0, 220);  // head centre from trunk (locomotion frame)
  for (std::size_t f = 0; f < frames; ++f) {
    const double t = static_cast<double>(f) / rate;
    const Eigen::Vector3d trunk = trunk0 + s.body_velocity * t;
    const Eigen::Vector3d a = Motion::ang(t);
    const Eigen::Matrix3d r = s.loc * rotationFromEulerZyx(a) * s.mount;
    const Eigen::Vector3d c = trunk + s.loc * (head_offset + Motion::osc(t));
    for (const auto& p : s.head_points) {
      d.xyz.push_back(c + r * p);
      d.valid.push_back(1);
    }
    for (const auto& p : s.trunk_points) {
      d.xyz.push_back(trunk + p);
      d.valid.push_back(1);
    }
  }
  return d;
}

// Pose, velocity and acceleration equal the known motion. In the interior SG(17,4) on these slow
// sinusoids at 100 Hz is exact to ~1e-4 of the amplitude (measured 0.0047 mm/s on 75 mm/s); in the
// first and last 8 samples the 'interp' edge fit is evaluated off-centre, where the truncation
// error of a 4th-order fit is larger (measured: 0.025 mm/s and 2.4 mm/s^2 on the 0.8 Hz, 15 mm
// axis), so the edges get their own, looser bounds.
void expectKnownMotion(const Trajectory& tr) {
  struct Worst {
    double pos = 0, vel = 0, acc = 0, ang = 0, rate = 0;
  };
  Worst inner, edge;
  const std::size_t n = tr.samples.size();
  for (std::size_t i = 0; i < n; ++i) {
    const auto& s = tr.samples[i];
    Worst& w = (i < 8 || i + 8 >= n) ? edge : inner;
    const Eigen::Vector3d p = Motion::osc(s.t);
    const Eigen::Vector3d v = Motion::oscD1(s.t);
    const Eigen::Vector3d acc = Motion::oscD2(s.t);
    const Eigen::Vector3d a = Motion::ang(s.t) * kDeg;
    const Eigen::Vector3d ad = Motion::angD1(s.t) * kDeg;
    for (int k = 0; k < 3; ++k) {
      const auto j = static_cast<std::size_t>(k);
      w.pos = std::max(w.pos, std::abs(s.pose[j] - p[k]));
      w.vel = std::max(w.vel, std::abs(s.velocity[j] - v[k]));
      w.acc = std::max(w.acc, std::abs(s.acceleration[j] - acc[k]));
      w.ang = std::max(w.ang, std::abs(s.pose[j + 3] - a[k]));
      w.rate = std::max(w.rate, std::abs(s.velocity[j + 3] - ad[k]));
    }
  }
  EXPECT_LT(inner.pos, 1e-4);   // mm (amplitudes 10-20 mm)
  EXPECT_LT(inner.vel, 0.01);   // mm/s (amplitudes 31-75 mm/s)
  EXPECT_LT(inner.acc, 0.05);   // mm/s^2 (amplitudes 71-379 mm/s^2)
  EXPECT_LT(inner.ang, 1e-4);   // deg (amplitudes 3-7 deg)
  EXPECT_LT(inner.rate, 1e-3);  // deg/s
  EXPECT_LT(edge.pos, 1e-3);
  EXPECT_LT(edge.vel, 0.05);
  EXPECT_LT(edge.acc, 5.0);
  EXPECT_LT(edge.ang, 1e-3);
  EXPECT_LT(edge.rate, 0.05);
  std::printf(
      "known motion: interior worst %.2g mm %.2g mm/s %.2g mm/s2 %.2g deg %.2g deg/s; "
      "edges %.2g %.2g %.2g %.2g %.2g\n",
      inner.pos, inner.vel, inner.acc, inner.ang, inner.rate, edge.pos, edge.vel, edge.acc,
      edge.ang, edge.rate);
}

TEST(HeadPose, RecoversKnownMotionOfFourMarkerHeadWalkingOvergroundWithC7) {
  Scene s;
  // Walking towards lab -x (as the Vicon sample): locomotion x = -x, y = -y, z = z.
  s.loc << -1, 0, 0, 0, -1, 0, 0, 0, 1;
  s.body_velocity = Eigen::Vector3d(-1000, 0, 0);
  s.head_labels = {"LFHD", "RFHD", "LBHD", "RBHD"};
  s.head_points = {{95, 40, 10}, {95, -40, 10}, {-95, 36, -10}, {-95, -36, -10}};
  s.trunk_labels = {"C7"};
  s.trunk_points = {{0, 0, 0}};
  s.mount = rotationFromEulerZyx({0.1, -0.2, 0.05});
  const MarkerData d = makeMarkers(s, 100.0, 400);
  HeadPoseReport rep;
  const Trajectory tr = computeHeadTrajectory(d, {}, &rep);
  EXPECT_EQ(rep.markers, HeadMarkerSet::kFourMarker);
  EXPECT_EQ(rep.progression, Progression::kC7);
  EXPECT_NEAR(rep.progression_speed_mm_s, 1000.0, 1e-6);
  EXPECT_NEAR(rep.forward_lab.x(), -1.0, 1e-9);
  ASSERT_EQ(tr.samples.size(), 400u);
  EXPECT_DOUBLE_EQ(tr.rate_hz, 100.0);
  EXPECT_DOUBLE_EQ(tr.samples[10].t, 0.1);
  expectKnownMotion(tr);
}

TEST(HeadPose, RecoversKnownMotionOfOpenSimTemplesTopSetOnTreadmillYUp) {
  Scene s;
  // OpenSim lab: x forward, y up, z right, so locomotion y (left) is lab -z.
  s.loc << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  s.body_velocity = Eigen::Vector3d::Zero();
  s.head_labels = {"R.Temple", "L.Temple", "Top.Head"};
  s.head_points = {{5, -70, -20}, {5, 70, -20}, {-10, 0, 40}};
  s.mount = rotationFromEulerZyx({-0.05, 0.15, 0.1});
  const MarkerData d = makeMarkers(s, 100.0, 400);
  HeadPoseReport rep;
  const Trajectory tr = computeHeadTrajectory(d, {}, &rep);
  EXPECT_EQ(rep.markers, HeadMarkerSet::kTemplesTop);
  EXPECT_EQ(rep.up, UpAxis::kY);
  EXPECT_EQ(rep.progression, Progression::kNone);
  expectKnownMotion(tr);
}

TEST(HeadPose, RecoversKnownMotionOfTopFrontRearSetWithShoulderProgression) {
  Scene s;
  s.loc.setIdentity();  // walking towards +x, z up
  s.body_velocity = Eigen::Vector3d(1280, 0, 0);
  s.head_labels = {"THEA", "FHEA", "RHEA"};
  s.head_points = {{0, 0, 100}, {90, 0, -50}, {-90, 0, -50}};
  s.trunk_labels = {"RSHO", "LSHO"};
  s.trunk_points = {{-20, -190, -250}, {-20, 190, -250}};
  s.mount = rotationFromEulerZyx({0.02, 0.3, -0.04});
  const MarkerData d = makeMarkers(s, 100.0, 400);
  HeadPoseReport rep;
  const Trajectory tr = computeHeadTrajectory(d, {}, &rep);
  EXPECT_EQ(rep.markers, HeadMarkerSet::kTopFrontRear);
  EXPECT_EQ(rep.progression, Progression::kShoulders);
  expectKnownMotion(tr);
}

TEST(HeadPose, RecoversKnownMotionFromFourMarkersUnderOtherNamesAtAnyRate) {
  // Another lab's names for the paper's four markers, a progression marker of its own, at the
  // capture rates of common systems.
  for (const double rate : {60.0, 100.0, 120.0, 240.0}) {
    Scene s;
    s.loc.setIdentity();
    s.body_velocity = Eigen::Vector3d(1100, 0, 0);
    s.head_labels = {"HeadFrontLeft", "HeadFrontRight", "HeadBackLeft", "HeadBackRight"};
    s.head_points = {{95, 40, 10}, {95, -40, 10}, {-95, 36, -10}, {-95, -36, -10}};
    s.trunk_labels = {"Neck"};
    s.trunk_points = {{0, 0, 0}};
    s.mount = rotationFromEulerZyx({0.1, -0.2, 0.05});
    const MarkerData d = makeMarkers(s, rate, static_cast<std::size_t>(4 * rate));
    HeadPoseOptions o;
    o.head_markers = s.head_labels;
    o.progression_marker = "Neck";
    HeadPoseReport rep;
    const Trajectory tr = computeHeadTrajectory(d, o, &rep);
    EXPECT_EQ(rep.markers, HeadMarkerSet::kCustom);
    EXPECT_EQ(rep.progression, Progression::kMarker);
    EXPECT_NEAR(rep.progression_speed_mm_s, 1100.0, 1e-6);
    EXPECT_DOUBLE_EQ(tr.rate_hz, rate);
    // The same interior bounds hold at every rate for positions and angles (the SG fit is exact
    // to well below them on these slow sines); derivatives are checked at 100 Hz above.
    double pos = 0, ang = 0;
    for (std::size_t i = 8; i + 8 < tr.samples.size(); ++i) {
      const auto& x = tr.samples[i];
      for (int k = 0; k < 3; ++k) {
        pos = std::max(pos, std::abs(x.pose[static_cast<std::size_t>(k)] - Motion::osc(x.t)[k]));
        ang = std::max(
            ang, std::abs(x.pose[static_cast<std::size_t>(k) + 3] - Motion::ang(x.t)[k] * kDeg));
      }
    }
    EXPECT_LT(pos, 1e-3) << rate << " Hz";
    EXPECT_LT(ang, 1e-3) << rate << " Hz";
  }
}

TEST(HeadPose, RecoversKnownMotionFromTwoTemplesAndAMidlineMarkerTopFrontOrChin) {
  // Three markers under any names: the temples and one on the midline; the frame's axes follow
  // from where the midline marker sits, so all three placements give the known motion.
  const std::vector<Eigen::Vector3d> midlines = {{-10, 0, 80}, {85, 0, 30}, {60, 0, -110}};
  for (const Eigen::Vector3d& mid : midlines) {
    Scene s;
    s.loc << 1, 0, 0, 0, 0, 1, 0, -1, 0;  // y up (OpenSim-like)
    s.body_velocity = Eigen::Vector3d::Zero();
    s.head_labels = {"RTMP", "LTMP", "MID"};
    // The temples placed so that the three markers' centroid (the head centre the code uses) is
    // the scene's centre of rotation, as in the other sets' tests.
    const Eigen::Vector3d half = -0.5 * mid;
    s.head_points = {half + Eigen::Vector3d(0, -70, 0), half + Eigen::Vector3d(0, 70, 0), mid};
    s.mount = rotationFromEulerZyx({-0.05, 0.15, 0.1});
    const MarkerData d = makeMarkers(s, 100.0, 400);
    HeadPoseOptions o;
    o.head_markers = {"RTMP", "LTMP", "MID"};
    o.progression = Progression::kNone;
    o.up = UpAxis::kY;  // named markers default to z up, like the four-marker set
    HeadPoseReport rep;
    const Trajectory tr = computeHeadTrajectory(d, o, &rep);
    EXPECT_EQ(rep.up, UpAxis::kY);
    expectKnownMotion(tr);
  }
}

TEST(HeadPose, CustomMarkersMustBeThreeOrFourAndPresent) {
  Scene s;
  s.loc.setIdentity();
  s.body_velocity = Eigen::Vector3d::Zero();
  s.head_labels = {"A", "B", "C"};
  s.head_points = {{5, -70, -20}, {5, 70, -20}, {-10, 0, 80}};
  s.mount.setIdentity();
  const MarkerData d = makeMarkers(s, 100.0, 100);
  HeadPoseOptions o;
  o.head_markers = {"A", "B"};
  EXPECT_THROW(computeHeadTrajectory(d, o), petmoco::ConfigError);
  o.head_markers = {"A", "B", "X"};
  EXPECT_THROW(computeHeadTrajectory(d, o), petmoco::ConfigError);
  o.head_markers = {"A", "B", "C"};
  o.progression_marker = "Nope";
  EXPECT_THROW(computeHeadTrajectory(d, o), petmoco::ConfigError);
}

TEST(HeadPose, FillsGapsByInterpolationAndReportsThem) {
  Scene s;
  s.loc.setIdentity();
  s.body_velocity = Eigen::Vector3d::Zero();
  s.head_labels = {"THEA", "FHEA", "RHEA"};
  s.head_points = {{0, 0, 100}, {90, 0, -50}, {-90, 0, -50}};
  s.mount.setIdentity();
  MarkerData d = makeMarkers(s, 100.0, 200);
  d.valid[50 * 3 + 1] = 0;  // FHEA at frame 50
  d.xyz[50 * 3 + 1] = Eigen::Vector3d::Constant(std::nan(""));
  HeadPoseReport rep;
  const Trajectory tr = computeHeadTrajectory(d, {}, &rep);
  EXPECT_EQ(rep.gap_samples_filled, 1u);
  EXPECT_NEAR(tr.samples[50].pose[0], Motion::osc(0.5).x(), 0.05);
}

TEST(HeadPose, MissingMarkersAndShortRecordsGiveConfigError) {
  MarkerData d;
  d.source = "x.trc";
  d.rate_hz = 60;
  d.frames = 30;
  d.labels = {"A"};
  d.xyz.assign(30, Eigen::Vector3d::Zero());
  d.valid.assign(30, 1);
  EXPECT_THROW(computeHeadTrajectory(d), petmoco::ConfigError);
  HeadPoseOptions o;
  o.markers = HeadMarkerSet::kFourMarker;
  try {
    computeHeadTrajectory(d, o);
    ADD_FAILURE() << "no throw";
  } catch (const petmoco::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("marker LFHD is missing"), std::string::npos) << e.what();
  }
  d.labels = {"THEA", "FHEA", "RHEA"};
  d.frames = 10;
  d.xyz.assign(30, Eigen::Vector3d::Zero());
  d.valid.assign(30, 1);
  EXPECT_THROW(computeHeadTrajectory(d), petmoco::ConfigError);  // 10 frames < SG window 17
}

// End to end on the real treadmill trial: the translation is the head centroid in the
// locomotion frame (x = OpenSim x, y = -OpenSim z, z = OpenSim y) minus its start, so its SG
// velocities must equal scipy's sg1_interp columns of the shared reference (to the CSV's rounding).
TEST(HeadPose, TreadmillVelocityEqualsScipyReferenceOfTheCentroid) {
  const std::string trc = kShared + "opensim_subject01_walk1_treadmill_60Hz_15s.trc";
  const std::string ref =
      kShared + "opensim_subject01_walk1_head_centroid_savgol17_4_reference.csv";
  std::ifstream in(ref);
  if (!in) {
    GTEST_SKIP() << "shared data absent: " << ref;
  }
  std::string line;
  std::getline(in, line);
  std::getline(in, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string f;
    std::vector<double> row;
    while (std::getline(ss, f, ',')) {
      row.push_back(std::stod(f));
    }
    rows.push_back(row);
  }
  HeadPoseReport rep;
  const Trajectory tr = computeHeadTrajectory(petmoco::motion::readTrc(trc), {}, &rep);
  EXPECT_EQ(rep.progression, Progression::kNone);  // treadmill: no progression removed
  ASSERT_EQ(tr.samples.size(), rows.size());
  const double sign[3] = {1, -1, 1};
  const std::size_t col[3] = {0, 2, 1};  // OpenSim axis for locomotion x, y, z
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t a = 0; a < 3; ++a) {
      const double sg0 = sign[a] * (rows[i][5 + col[a]] - rows[0][2 + col[a]]);
      EXPECT_NEAR(tr.samples[i].pose[a], sg0, 1e-6) << "row " << i << " axis " << a;
      EXPECT_NEAR(tr.samples[i].velocity[a], sign[a] * rows[i][8 + col[a]], 1e-6) << i;
      EXPECT_NEAR(tr.samples[i].acceleration[a], sign[a] * rows[i][11 + col[a]], 1e-5) << i;
    }
  }
}

double peakToPeak(const Trajectory& tr, std::size_t axis) {
  double lo = 1e300, hi = -1e300;
  for (const auto& s : tr.samples) {
    lo = std::min(lo, s.pose[axis]);
    hi = std::max(hi, s.pose[axis]);
  }
  return hi - lo;
}

double peakAbsRate(const Trajectory& tr) {
  double m = 0;
  for (const auto& s : tr.samples) {
    for (std::size_t a = 3; a < 6; ++a) {
      m = std::max(m, std::abs(s.velocity[a]));
    }
  }
  return m;
}

// The three recordings against the facts in the README of PETMOCO_SHARED_DATA_DIR/mocap (computed
// there with an independent reader and SG): each marker set's frame sits within 35 deg of the
// locomotion frame at the start (signs right); vertical and lateral peak-to-peak and the peak
// angular rate (README: 90/142 mm and ~50 deg/s treadmill, 50/115 mm and ~66 deg/s Vicon, 52/71 mm
// and ~25 deg/s MAC) agree within the stated ranges (the README detrends linearly, we remove the
// start).
TEST(HeadPose, RealRecordingsAgreeWithTheDataReadme) {
  struct Case {
    std::string file;
    HeadMarkerSet set;
    Progression progression;
    double vertical_lo, vertical_hi, lateral_lo, lateral_hi, rate_lo, rate_hi;
  };
  const Case cases[] = {
      {"opensim_subject01_walk1_treadmill_60Hz_15s.trc", HeadMarkerSet::kTemplesTop,
       Progression::kNone, 75, 105, 125, 165, 40, 60},
      {"c3dorg_sample32_vicon_zerowire_PiG_100Hz.c3d", HeadMarkerSet::kFourMarker, Progression::kC7,
       40, 65, 95, 135, 55, 80},
      {"c3dorg_sample00_MotionAnalysis_Walk1_60Hz.c3d", HeadMarkerSet::kTopFrontRear,
       Progression::kShoulders, 42, 65, 60, 85, 18, 32},
  };
  for (const Case& c : cases) {
    const std::string path = kShared + c.file;
    if (!std::ifstream(path)) {
      GTEST_SKIP() << "shared data absent: " << path;
    }
    SCOPED_TRACE(c.file);
    HeadPoseReport rep;
    const Trajectory tr = computeHeadTrajectory(petmoco::motion::readMarkers(path), {}, &rep);
    EXPECT_EQ(rep.markers, c.set);
    EXPECT_EQ(rep.progression, c.progression);
    const double start_angle = Eigen::AngleAxisd(rep.start_rotation).angle() * kDeg;
    EXPECT_LT(start_angle, 35.0);
    const double vertical = peakToPeak(tr, 2);
    EXPECT_GT(vertical, c.vertical_lo);
    EXPECT_LT(vertical, c.vertical_hi);
    const double lateral = peakToPeak(tr, 1);
    EXPECT_GT(lateral, c.lateral_lo);
    EXPECT_LT(lateral, c.lateral_hi);
    EXPECT_GT(peakAbsRate(tr), c.rate_lo);
    EXPECT_LT(peakAbsRate(tr), c.rate_hi);
  }
}

}  // namespace
