// SPDX-License-Identifier: MIT
// Statistics, interpolation, time-shift fits and sliding cross-correlation.
#include "analysis.hpp"

#include <algorithm>
#include <cmath>

#include "petmoco/filter/savgol.hpp"

namespace petmoco::experiment {

MeanSd meanSd(const std::vector<double>& x) {
  MeanSd r;
  r.n = x.size();
  if (x.empty()) return r;
  double s = 0.0;
  for (const double v : x) s += v;
  r.mean = s / static_cast<double>(x.size());
  double q = 0.0;
  for (const double v : x) q += (v - r.mean) * (v - r.mean);
  r.sd = std::sqrt(q / static_cast<double>(x.size()));
  return r;
}

double maxOf(const std::vector<double>& x) {
  double m = -HUGE_VAL;
  for (const double v : x) m = std::max(m, v);
  return x.empty() ? NAN : m;
}

double quantile(std::vector<double> x, double q) {
  if (x.empty()) return NAN;
  std::sort(x.begin(), x.end());
  const double pos = q * static_cast<double>(x.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(pos));
  if (i + 1 >= x.size()) return x.back();
  return x[i] + (pos - static_cast<double>(i)) * (x[i + 1] - x[i]);
}

namespace {

std::size_t intervalOf(const std::vector<double>& t, double time) {
  const auto it = std::upper_bound(t.begin(), t.end(), time);
  std::size_t i = it == t.begin() ? 0 : static_cast<std::size_t>(it - t.begin()) - 1;
  if (i + 1 >= t.size()) i = t.size() - 2;
  return i;
}

}  // namespace

double Signal::at(double time) const {
  if (t.empty()) return NAN;
  if (t.size() == 1 || time <= t.front()) return x.front();
  if (time >= t.back()) return x.back();
  const std::size_t i = intervalOf(t, time);
  const double h = t[i + 1] - t[i];
  const double u = (time - t[i]) / h;
  if (dx.size() == x.size()) {
    const double u2 = u * u, u3 = u2 * u;
    return (2 * u3 - 3 * u2 + 1) * x[i] + (u3 - 2 * u2 + u) * h * dx[i] +
           (-2 * u3 + 3 * u2) * x[i + 1] + (u3 - u2) * h * dx[i + 1];
  }
  return x[i] + u * (x[i + 1] - x[i]);
}

double Signal::rateAt(double time) const {
  if (t.size() < 2) return 0.0;
  const double c = std::clamp(time, t.front(), t.back());
  const std::size_t i = intervalOf(t, c);
  const double u = (c - t[i]) / (t[i + 1] - t[i]);
  if (dx.size() == x.size()) return dx[i] + u * (dx[i + 1] - dx[i]);
  return (x[i + 1] - x[i]) / (t[i + 1] - t[i]);
}

MeanSd residual(const std::vector<double>& t, const std::vector<double>& measured,
                const Signal& reference, double tau, bool use_rate) {
  std::vector<double> e;
  e.reserve(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double tr = t[i] - tau;
    if (!reference.covers(tr)) continue;
    e.push_back(std::fabs(measured[i] - (use_rate ? reference.rateAt(tr) : reference.at(tr))));
  }
  return meanSd(e);
}

ShiftFit fitShift(const std::vector<double>& t, const std::vector<double>& measured,
                  const Signal& reference, double lo, double hi) {
  const auto cost = [&](double tau) {
    double s = 0.0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double tr = t[i] - tau;
      if (!reference.covers(tr)) continue;
      const double d = measured[i] - reference.at(tr);
      s += d * d;
      ++n;
    }
    return n > 0 ? s / static_cast<double>(n) : HUGE_VAL;
  };
  const double step = 1e-4;
  double best = lo, best_cost = HUGE_VAL;
  for (double tau = lo; tau <= hi + 1e-12; tau += step) {
    const double c = cost(tau);
    if (c < best_cost) {
      best_cost = c;
      best = tau;
    }
  }
  // Parabola through the best grid point and its neighbours.
  const double cm = cost(best - step), cp = cost(best + step);
  const double denom = cm - 2.0 * best_cost + cp;
  if (std::isfinite(cm) && std::isfinite(cp) && denom > 0.0) {
    best += 0.5 * step * (cm - cp) / denom;
  }
  ShiftFit f;
  f.tau_s = best;
  f.abs_error = residual(t, measured, reference, best);
  f.n = f.abs_error.n;
  return f;
}

std::vector<double> slidingLags(const std::vector<double>& a_in, const std::vector<double>& b_in,
                                double dt_in, double window_s, double step_s, double max_lag_s,
                                double min_sd) {
  // Decimated to at most 500 Hz (the parabola through the peak keeps sub-sample resolution).
  const std::size_t every =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(2e-3 / dt_in)));
  std::vector<double> a, b;
  for (std::size_t i = 0; i < a_in.size() && i < b_in.size(); i += every) {
    a.push_back(a_in[i]);
    b.push_back(b_in[i]);
  }
  const double dt = dt_in * static_cast<double>(every);
  std::vector<double> lags;
  const auto w = static_cast<std::size_t>(std::llround(window_s / dt));
  const auto step = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(step_s / dt)));
  const auto maxlag = static_cast<std::size_t>(std::llround(max_lag_s / dt));
  const std::size_t n = std::min(a.size(), b.size());
  for (std::size_t start = 0; start + w + maxlag <= n; start += step) {
    // The leader's window [start, start + w); the follower's shifted by k.
    double ma = 0.0;
    for (std::size_t i = start; i < start + w; ++i) ma += a[i];
    ma /= static_cast<double>(w);
    double va = 0.0;
    for (std::size_t i = start; i < start + w; ++i) va += (a[i] - ma) * (a[i] - ma);
    if (std::sqrt(va / static_cast<double>(w)) < min_sd) continue;
    std::vector<double> r(maxlag + 1, -2.0);
    for (std::size_t k = 0; k <= maxlag; ++k) {
      double mb = 0.0;
      for (std::size_t i = start; i < start + w; ++i) mb += b[i + k];
      mb /= static_cast<double>(w);
      double cab = 0.0, vb = 0.0;
      for (std::size_t i = start; i < start + w; ++i) {
        cab += (a[i] - ma) * (b[i + k] - mb);
        vb += (b[i + k] - mb) * (b[i + k] - mb);
      }
      r[k] = vb > 0.0 ? cab / std::sqrt(va * vb) : -2.0;
    }
    const auto best = static_cast<std::size_t>(std::max_element(r.begin(), r.end()) - r.begin());
    double lag = static_cast<double>(best);
    if (best > 0 && best < maxlag) {
      const double denom = r[best - 1] - 2.0 * r[best] + r[best + 1];
      if (denom < 0.0) lag += 0.5 * (r[best - 1] - r[best + 1]) / denom;
    }
    if (best == maxlag) continue;  // no peak inside the range
    lags.push_back(lag * dt);
  }
  return lags;
}

std::vector<double> savgolDerivative(const std::vector<double>& x, double rate_hz, int window,
                                     int order) {
  filter::SavgolOptions o;
  o.window = window;
  o.order = order;
  o.deriv = 1;
  o.delta = 1.0 / rate_hz;
  return filter::savgolFilter(x, o);
}

}  // namespace petmoco::experiment
