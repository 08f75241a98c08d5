// SPDX-License-Identifier: MIT
// Savitzky-Golay against scipy (reference CSVs, scipy's own test cases) and hand-derived cases.
#include "petmoco/filter/savgol.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "petmoco/error.hpp"

namespace {

using petmoco::filter::savgolCoeffs;
using petmoco::filter::savgolFilter;
using petmoco::filter::SavgolMode;
using petmoco::filter::SavgolOptions;
using petmoco::filter::StreamingSavgol;

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string field;
  while (std::getline(ss, field, ',')) {
    out.push_back(field);
  }
  return out;
}

SavgolOptions opts(int window, int order, int deriv = 0, SavgolMode mode = SavgolMode::kInterp,
                   double delta = 1.0, double cval = 0.0) {
  SavgolOptions o;
  o.window = window;
  o.order = order;
  o.deriv = deriv;
  o.mode = mode;
  o.delta = delta;
  o.cval = cval;
  return o;
}

void expectNear(const std::vector<double>& got, const std::vector<double>& want, double tol) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_NEAR(got[i], want[i], tol) << "at index " << i;
  }
}

// Savitzky & Golay (1964): the (17,4) smoothing weights are [195,-195,...]/4199.
TEST(SavitzkyGolay, CoefficientsMatchIntegerFormOf17By4) {
  const std::vector<double> integer = {195, -195, -260, -117, 135,  415,  660,  825, 883,
                                       825, 660,  415,  135,  -117, -260, -195, 195};
  const std::vector<double> c = savgolCoeffs(17, 4, 0, 1.0, -1);
  ASSERT_EQ(c.size(), integer.size());
  for (std::size_t i = 0; i < c.size(); ++i) {
    EXPECT_NEAR(c[i], integer[i] / 4199.0, 1e-15);
  }
}

// scipy savgol_coeffs(17, 4, deriv) gives the deriv 1 and 2 weights in 'conv' order (reversed 'dot'
// order).
TEST(SavitzkyGolay, DerivativeCoefficientsMatchScipyConvOrder) {
  const std::vector<double> d1_conv = {-0.0321637427, 0.0042139663, 0.0276487788,
                                       0.0399896801,  0.0430856553, 0.0387856897,
                                       0.0289387685,  0.0153938768, 0.0};
  const std::vector<double> d2_conv = {-0.0211558308, 0.0143188854,  0.0267027864,
                                       0.0238648091,  0.0124632849,  -0.0020540605,
                                       -0.0154501072, -0.0246983409, -0.0279828531};
  const std::vector<double> d1 = savgolCoeffs(17, 4, 1, 1.0, -1);
  const std::vector<double> d2 = savgolCoeffs(17, 4, 2, 1.0, -1);
  for (std::size_t i = 0; i < d1_conv.size(); ++i) {
    EXPECT_NEAR(d1[16 - i], d1_conv[i], 1e-10) << i;
    EXPECT_NEAR(d1[i], -d1_conv[i], 1e-10) << i;  // antisymmetric
    EXPECT_NEAR(d2[16 - i], d2_conv[i], 1e-10) << i;
    EXPECT_NEAR(d2[i], d2_conv[i], 1e-10) << i;  // symmetric
  }
}

// Hand derivation: a 3-point linear fit's slope is (x2 - x0)/2; at the newest point of a 3-point
// linear fit the value is (5x2 + 2x1 - x0)/6.
TEST(SavitzkyGolay, SmallCoefficientsMatchHandDerivation) {
  expectNear(savgolCoeffs(3, 1, 1, 1.0, -1), {-0.5, 0.0, 0.5}, 1e-15);
  expectNear(savgolCoeffs(3, 1, 0, 1.0, 2), {-1.0 / 6, 2.0 / 6, 5.0 / 6}, 1e-15);
  expectNear(savgolCoeffs(5, 2, 1, 0.5, -1), {-0.4, -0.2, 0.0, 0.2, 0.4}, 1e-15);
  // deriv > order: the derivative of the fitted polynomial is zero.
  expectNear(savgolCoeffs(5, 1, 2, 1.0, -1), {0, 0, 0, 0, 0}, 0.0);
}

// scipy test_savitzky_golay.py: [1,2,1], window 3, order 1, in three modes.
TEST(SavitzkyGolay, MatchesScipyThreeSampleCases) {
  const std::vector<double> x = {1, 2, 1};
  expectNear(savgolFilter(x, opts(3, 1, 0, SavgolMode::kConstant)), {1, 4.0 / 3, 1}, 1e-15);
  expectNear(savgolFilter(x, opts(3, 1, 0, SavgolMode::kMirror)), {5.0 / 3, 4.0 / 3, 5.0 / 3},
             1e-15);
  expectNear(savgolFilter(x, opts(3, 1, 0, SavgolMode::kWrap)), {4.0 / 3, 4.0 / 3, 4.0 / 3}, 1e-15);
  expectNear(savgolFilter({3.0}, opts(3, 1, 0, SavgolMode::kNearest)), {3.0}, 1e-15);
}

// The savgol_filter docstring example.
TEST(SavitzkyGolay, MatchesScipyDocstringExample) {
  const std::vector<double> x = {2, 2, 5, 2, 1, 0, 1, 4, 9};
  expectNear(
      savgolFilter(x, opts(5, 2)),
      {1.6571428571, 3.1714285714, 3.5428571429, 2.8571428571, 0.6571428571, 0.1714285714, 1, 4, 9},
      1e-10);
  const std::vector<double> nearest = savgolFilter(x, opts(5, 2, 0, SavgolMode::kNearest));
  EXPECT_NEAR(nearest[7], 4.6, 1e-10);
  EXPECT_NEAR(nearest[8], 7.9714285714, 1e-10);
}

// scipy's test_sg_filter_interp_edges: window 7, order 3 reproduces t, 3t², t³-t and their
// derivatives exactly, edges included.
TEST(SavitzkyGolay, InterpModeIsExactForCubicsIncludingEdges) {
  std::vector<double> t(21);
  for (int i = 0; i < 21; ++i) {
    t[static_cast<std::size_t>(i)] = -5.0 + 0.5 * i;
  }
  const double delta = 0.5;
  struct Poly {
    double (*f)(double);
    double (*d1)(double);
    double (*d2)(double);
  };
  const Poly polys[] = {
      {[](double s) { return s; }, [](double) { return 1.0; }, [](double) { return 0.0; }},
      {[](double s) { return 3 * s * s; }, [](double s) { return 6 * s; },
       [](double) { return 6.0; }},
      {[](double s) { return s * s * s - s; }, [](double s) { return 3 * s * s - 1; },
       [](double s) { return 6 * s; }},
  };
  for (const Poly& p : polys) {
    std::vector<double> x, d1, d2;
    for (const double s : t) {
      x.push_back(p.f(s));
      d1.push_back(p.d1(s));
      d2.push_back(p.d2(s));
    }
    expectNear(savgolFilter(x, opts(7, 3, 0, SavgolMode::kInterp, delta)), x, 1e-12);
    expectNear(savgolFilter(x, opts(7, 3, 1, SavgolMode::kInterp, delta)), d1, 1e-12);
    expectNear(savgolFilter(x, opts(7, 3, 2, SavgolMode::kInterp, delta)), d2, 1e-12);
  }
}

// scipy's test_sg_coeffs_exact: a cubic through window 9, order 4 is exact in the interior.
TEST(SavitzkyGolay, CubicIsExactInInteriorForAllModes) {
  std::vector<double> x(30), d1(30), d2(30);
  const double dt = 0.25;
  for (int i = 0; i < 30; ++i) {
    const double s = i * dt;
    x[static_cast<std::size_t>(i)] = 0.5 * s * s * s - s * s + 2;
    d1[static_cast<std::size_t>(i)] = 1.5 * s * s - 2 * s;
    d2[static_cast<std::size_t>(i)] = 3 * s - 2;
  }
  for (const SavgolMode mode : {SavgolMode::kMirror, SavgolMode::kNearest, SavgolMode::kConstant,
                                SavgolMode::kWrap, SavgolMode::kInterp}) {
    const auto y0 = savgolFilter(x, opts(9, 4, 0, mode, dt));
    const auto y1 = savgolFilter(x, opts(9, 4, 1, mode, dt));
    const auto y2 = savgolFilter(x, opts(9, 4, 2, mode, dt));
    for (std::size_t i = 4; i < 26; ++i) {
      EXPECT_NEAR(y0[i], x[i], 1e-12);
      EXPECT_NEAR(y1[i], d1[i], 1e-11);
      EXPECT_NEAR(y2[i], d2[i], 1e-10);
    }
  }
}

// Every edge mode against scipy 1.10.1 on generated signals (tests/data/motion/
// savgol_modes_scipy.csv, written by make_savgol_modes_fixture.py next to it), including signals
// shorter than the window, where the padding repeats.
TEST(SavitzkyGolay, MatchesScipyInEveryEdgeMode) {
  std::ifstream in(std::string(PETMOCO_TEST_DATA_DIR) + "/motion/savgol_modes_scipy.csv");
  ASSERT_TRUE(in) << "fixture savgol_modes_scipy.csv missing";
  struct Case {
    SavgolOptions o;
    std::vector<double> x, y;
  };
  std::map<int, Case> cases;
  std::string line;
  std::getline(in, line);  // comment
  std::getline(in, line);  // header
  const std::map<std::string, SavgolMode> modes = {{"interp", SavgolMode::kInterp},
                                                   {"mirror", SavgolMode::kMirror},
                                                   {"nearest", SavgolMode::kNearest},
                                                   {"constant", SavgolMode::kConstant},
                                                   {"wrap", SavgolMode::kWrap}};
  while (std::getline(in, line)) {
    const auto f = splitCsv(line);
    ASSERT_EQ(f.size(), 11u) << line;
    Case& c = cases[std::stoi(f[0])];
    c.o = opts(std::stoi(f[3]), std::stoi(f[4]), std::stoi(f[5]), modes.at(f[2]), std::stod(f[6]),
               std::stod(f[7]));
    c.x.push_back(std::stod(f[9]));
    c.y.push_back(std::stod(f[10]));
  }
  ASSERT_GT(cases.size(), 100u);
  int seen_modes[5] = {0, 0, 0, 0, 0};
  for (const auto& [id, c] : cases) {
    ++seen_modes[static_cast<int>(c.o.mode)];
    const std::vector<double> y = savgolFilter(c.x, c.o);
    ASSERT_EQ(y.size(), c.y.size());
    double scale = 0.0;
    for (const double v : c.y) {
      scale = std::max(scale, std::abs(v));
    }
    for (std::size_t i = 0; i < y.size(); ++i) {
      // 1e-9 relative to the case's largest output (scipy itself differs from exact by ~1e-13).
      EXPECT_NEAR(y[i], c.y[i], 1e-9 * std::max(scale, 1.0))
          << "case " << id << " window " << c.o.window << " order " << c.o.order << " deriv "
          << c.o.deriv << " mode " << static_cast<int>(c.o.mode) << " index " << i;
    }
  }
  for (const int n : seen_modes) {
    EXPECT_GT(n, 0);
  }
}

// The head centroid mean(R.Temple, L.Temple, Top.Head) straight from the TRC, computed as numpy
// does ((a + b) + c) / 3, so the filter sees exactly scipy's input (the CSV's raw columns are
// rounded to 9 decimals, which alone moves the 2nd derivative by up to ~1e-6). A small independent
// parser: tab-separated, labels on line 4, each label spanning X, Y, Z columns.
std::vector<std::vector<double>> trcHeadCentroid(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<double>> xyz(3);
  if (!in) {
    return xyz;
  }
  std::string line;
  std::vector<std::string> lines;
  for (int i = 0; i < 5 && std::getline(in, line); ++i) {
    lines.push_back(line);
  }
  std::vector<std::string> labels;
  {
    std::stringstream ss(lines.at(3));
    std::string f;
    while (std::getline(ss, f, '\t')) {
      labels.push_back(f);
    }
  }
  std::vector<std::size_t> cols;
  for (const std::string name : {"R.Temple", "L.Temple", "Top.Head"}) {
    for (std::size_t k = 0; k < labels.size(); ++k) {
      if (labels[k] == name) {
        cols.push_back(k);
      }
    }
  }
  if (cols.size() != 3) {
    return xyz;
  }
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string v;
    while (std::getline(ss, v, '\t')) {
      f.push_back(v);
    }
    if (f.size() < 3) {
      continue;
    }
    for (std::size_t a = 0; a < 3; ++a) {
      const double s = std::stod(f.at(cols[0] + a)) + std::stod(f.at(cols[1] + a));
      xyz[a].push_back((s + std::stod(f.at(cols[2] + a))) / 3.0);
    }
  }
  return xyz;
}

// PETMOCO_SHARED_DATA_DIR/mocap: scipy 1.10.1 savgol_filter(17, 4, delta=1/60) on the real head
// centroid, interp d0/d1/d2 and mirror d1, every row, edges included. The CSV holds 9 decimals, so
// the bound is the looser of 1e-9 relative and the 9-decimal rounding (5e-10 absolute, plus 1e-12
// relative for the decimal conversion) of the CSV. For deriv 2 (x 3600 from delta = 1/60, values of
// ~1700 mm in, ~10 mm/s^2 out) scipy's own rounding error is larger than that: exact rational
// arithmetic gives -8.514612407711 at sg2_interp_x row 18, scipy wrote -8.514612397, petmoco gives
// -8.514612407729. So deriv 2 is held to 2e-11 of the column's full scale instead (measured worst
// difference: 7.6e-12 of full scale, 2.5e-8 mm/s^2 on the y axis).
TEST(SavitzkyGolay, MatchesScipyReferenceOnRealHeadData) {
  const std::string dir = std::string(PETMOCO_SHARED_DATA_DIR) + "/mocap/";
  const std::string path = dir + "opensim_subject01_walk1_head_centroid_savgol17_4_reference.csv";
  std::ifstream in(path);
  if (!in) {
    GTEST_SKIP() << "shared data absent: " << path;
  }
  std::string line;
  std::getline(in, line);  // '#' comment naming the scipy call
  std::getline(in, line);
  const std::vector<std::string> header = splitCsv(line);
  ASSERT_EQ(header.size(), 17u);
  std::vector<std::vector<double>> cols(17);
  while (std::getline(in, line)) {
    const auto f = splitCsv(line);
    ASSERT_EQ(f.size(), 17u);
    for (std::size_t k = 0; k < 17; ++k) {
      cols[k].push_back(std::stod(f[k]));
    }
  }
  ASSERT_EQ(cols[0].size(), 900u);
  const auto centroid = trcHeadCentroid(dir + "opensim_subject01_walk1_treadmill_60Hz_15s.trc");
  ASSERT_EQ(centroid[0].size(), 900u) << "TRC head markers not found";
  auto tolerance = [](double want) {
    return std::max(1e-9 * std::abs(want), 5e-10 + 1e-12 * std::abs(want));
  };
  const double delta = 1.0 / 60.0;
  for (std::size_t axis = 0; axis < 3; ++axis) {
    const std::vector<double>& raw = centroid[axis];
    for (std::size_t i = 0; i < raw.size(); ++i) {
      ASSERT_NEAR(raw[i], cols[2 + axis][i], tolerance(cols[2 + axis][i])) << "raw row " << i;
    }
    struct Col {
      std::size_t index;
      int deriv;
      SavgolMode mode;
    };
    const Col checks[] = {{5 + axis, 0, SavgolMode::kInterp},
                          {8 + axis, 1, SavgolMode::kInterp},
                          {11 + axis, 2, SavgolMode::kInterp},
                          {14 + axis, 1, SavgolMode::kMirror}};
    for (const Col& c : checks) {
      const std::vector<double> y = savgolFilter(raw, opts(17, 4, c.deriv, c.mode, delta));
      const std::vector<double>& want = cols[c.index];
      double full_scale = 0.0;
      for (const double v : want) {
        full_scale = std::max(full_scale, std::abs(v));
      }
      for (std::size_t i = 0; i < y.size(); ++i) {
        const double tol =
            c.deriv == 2 ? std::max(tolerance(want[i]), 2e-11 * full_scale) : tolerance(want[i]);
        ASSERT_NEAR(y[i], want[i], tol) << header[c.index] << " row " << i;
      }
    }
  }
}

TEST(SavitzkyGolay, RejectsInvalidOptionsWithConfigError) {
  const std::vector<double> x(20, 1.0);
  EXPECT_THROW(savgolFilter(x, opts(16, 4)), petmoco::ConfigError);  // even
  EXPECT_THROW(savgolFilter(x, opts(5, 5)), petmoco::ConfigError);   // order >= window
  EXPECT_THROW(savgolFilter(x, opts(5, -1)), petmoco::ConfigError);
  EXPECT_THROW(savgolFilter(x, opts(5, 2, -1)), petmoco::ConfigError);
  EXPECT_THROW(savgolFilter(x, opts(5, 2, 1, SavgolMode::kInterp, 0.0)), petmoco::ConfigError);
  EXPECT_THROW(savgolFilter(x, opts(21, 2)), petmoco::ConfigError);  // interp needs n >= window
  EXPECT_NO_THROW(savgolFilter(x, opts(21, 2, 0, SavgolMode::kMirror)));
  EXPECT_THROW(savgolCoeffs(5, 2, 0, 1.0, 5), petmoco::ConfigError);
  EXPECT_THROW(StreamingSavgol(4, 2), petmoco::ConfigError);
  try {
    savgolFilter(x, opts(16, 4));
  } catch (const petmoco::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("window = 16"), std::string::npos) << e.what();
  }
}

// The streaming estimate equals scipy 'interp' evaluated at the newest sample of each prefix,
// i.e. the last output of savgolFilter on x[0..i] (an independent code path: the edge fit).
TEST(StreamingSavgol, EqualsInterpModeLastSampleOfEveryPrefix) {
  std::vector<double> x;
  for (int i = 0; i < 80; ++i) {
    x.push_back(std::sin(0.21 * i) * 5 + 0.01 * i * i + ((i * 7919) % 13) * 0.1);
  }
  for (int deriv = 0; deriv <= 2; ++deriv) {
    StreamingSavgol sg(17, 4, deriv, 0.01);
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double v = sg.push(x[i]);
      if (i + 1 >= 17) {
        const std::vector<double> prefix(x.begin(), x.begin() + static_cast<long>(i) + 1);
        const std::vector<double> y =
            savgolFilter(prefix, opts(17, 4, deriv, SavgolMode::kInterp, 0.01));
        EXPECT_NEAR(v, y.back(), 1e-9 * std::max(1.0, std::abs(y.back()))) << i;
        EXPECT_TRUE(sg.ready());
      } else {
        EXPECT_FALSE(sg.ready());
      }
    }
  }
}

// Start-up: with n < window samples the fit has order min(order, n-1), so a line is tracked exactly
// from the second sample on, and the first sample is returned as is.
TEST(StreamingSavgol, StartUpFitsAvailableSamplesExactlyForALine) {
  StreamingSavgol value(17, 4, 0, 0.5);
  StreamingSavgol slope(17, 4, 1, 0.5);
  for (int i = 0; i < 40; ++i) {
    const double x = 3.0 + 2.0 * (0.5 * i);
    EXPECT_NEAR(value.push(x), x, 1e-11) << i;
    const double s = slope.push(x);
    if (i >= 1) {
      EXPECT_NEAR(s, 2.0, 1e-11) << i;
    } else {
      EXPECT_EQ(s, 0.0);
    }
  }
  value.reset();
  EXPECT_FALSE(value.ready());
  EXPECT_EQ(value.push(7.0), 7.0);
}

}  // namespace
