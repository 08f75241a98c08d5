// SPDX-License-Identifier: MIT
// Savitzky-Golay weights (least-squares polynomial fits), scipy-compatible filtering and the
// streaming form.
#include "petmoco/filter/savgol.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <string>

#include "petmoco/error.hpp"

namespace petmoco::filter {
namespace {

void checkOptions(int window, int order, int deriv, double delta) {
  const std::string where = "Savitzky-Golay options: ";
  if (window < 1) {
    throw ConfigError(where + "window = " + std::to_string(window) + " must be >= 1");
  }
  if (window % 2 == 0) {
    throw ConfigError(where + "window = " + std::to_string(window) +
                      " must be odd (even windows are not supported)");
  }
  if (order < 0) {
    throw ConfigError(where + "order = " + std::to_string(order) + " must be >= 0");
  }
  if (order >= window) {
    throw ConfigError(where + "order = " + std::to_string(order) +
                      " must be less than window = " + std::to_string(window));
  }
  if (deriv < 0) {
    throw ConfigError(where + "deriv = " + std::to_string(deriv) + " must be >= 0");
  }
  if (!std::isfinite(delta) || delta <= 0.0) {
    throw ConfigError(where + "delta = " + std::to_string(delta) + " must be finite and > 0");
  }
}

// Weights, in time order, of the deriv-th derivative at sample `pos` of the least-squares
// polynomial of degree `order` through `n` samples spaced `delta` (n > order, no checks).
//
// The fit's value is p(s) = sum_k a_k s^k with s = (j - pos)/scale, so the deriv-th derivative at
// the evaluation point (s = 0) is deriv!·a_deriv/(scale·delta)^deriv. a = (VᵀV)⁻¹Vᵀx for the
// Vandermonde V (n x (order+1)); with V = QR, a = R⁻¹Qᵀx, so the weights are the row
// deriv!/(scale·delta)^deriv · e_derivᵀ R⁻¹ Qᵀ. Scaling s to [-1, 1] keeps V well conditioned.
// This is the same quantity scipy computes as the minimum-norm lstsq solution of Aᵀ-form
// equations, i.e. weights that reproduce every polynomial of degree <= order exactly.
std::vector<double> fitWeights(int n, int order, int deriv, double delta, int pos) {
  std::vector<double> w(static_cast<std::size_t>(n), 0.0);
  if (deriv > order) {
    return w;  // scipy: the derivative of a degree-`order` polynomial of higher order is zero
  }
  const double scale = std::max(1.0, static_cast<double>(std::max(pos, n - 1 - pos)));
  Eigen::MatrixXd v(n, order + 1);
  for (int j = 0; j < n; ++j) {
    const double s = (j - pos) / scale;
    double p = 1.0;
    for (int k = 0; k <= order; ++k) {
      v(j, k) = p;
      p *= s;
    }
  }
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(v);
  const Eigen::MatrixXd r = qr.matrixQR().topRows(order + 1).triangularView<Eigen::Upper>();
  // Row e_derivᵀ R⁻¹: solve Rᵀ z = e_deriv.
  Eigen::VectorXd e = Eigen::VectorXd::Zero(order + 1);
  e(deriv) = 1.0;
  const Eigen::VectorXd z = r.transpose().triangularView<Eigen::Lower>().solve(e);
  // Weights = Q_thin z (Q_thin: the first order+1 columns of Q).
  Eigen::VectorXd full = Eigen::VectorXd::Zero(n);
  full.head(order + 1) = z;
  const Eigen::VectorXd wq = qr.householderQ() * full;
  double factor = 1.0;
  for (int k = 2; k <= deriv; ++k) {
    factor *= k;
  }
  factor /= std::pow(scale * delta, deriv);
  for (int j = 0; j < n; ++j) {
    w[static_cast<std::size_t>(j)] = factor * wq(j);
  }
  return w;
}

// Index into a signal of length n for a padded position i, as scipy.ndimage.convolve1d extends
// it; -1 means "use cval" (constant mode).
long padIndex(long i, long n, SavgolMode mode) {
  if (i >= 0 && i < n) {
    return i;
  }
  switch (mode) {
    case SavgolMode::kNearest:
      return i < 0 ? 0 : n - 1;
    case SavgolMode::kWrap: {
      const long m = i % n;
      return m < 0 ? m + n : m;
    }
    case SavgolMode::kMirror: {
      if (n == 1) {
        return 0;
      }
      const long period = 2 * (n - 1);
      long m = i % period;
      if (m < 0) {
        m += period;
      }
      return m < n ? m : period - m;
    }
    case SavgolMode::kConstant:
    case SavgolMode::kInterp:
    default:
      return -1;
  }
}

}  // namespace

std::vector<double> savgolCoeffs(int window, int order, int deriv, double delta, int pos) {
  checkOptions(window, order, deriv, delta);
  if (pos < 0) {
    pos = window / 2;
  }
  if (pos >= window) {
    throw ConfigError("Savitzky-Golay options: pos = " + std::to_string(pos) +
                      " must be inside the window [0, " + std::to_string(window) + ")");
  }
  return fitWeights(window, order, deriv, delta, pos);
}

std::vector<double> savgolFilter(const std::vector<double>& x, const SavgolOptions& options) {
  checkOptions(options.window, options.order, options.deriv, options.delta);
  const long n = static_cast<long>(x.size());
  const long w = options.window;
  const long half = w / 2;
  std::vector<double> y(x.size(), 0.0);
  if (options.mode == SavgolMode::kInterp) {
    if (n < w) {
      throw ConfigError("Savitzky-Golay options: mode 'interp' needs at least window = " +
                        std::to_string(w) + " samples, the signal has " + std::to_string(n));
    }
  }
  if (n == 0) {
    return y;
  }
  const std::vector<double> centre = fitWeights(options.window, options.order, options.deriv,
                                                options.delta, static_cast<int>(half));
  for (long i = 0; i < n; ++i) {
    const bool inside = i - half >= 0 && i + half < n;
    if (options.mode == SavgolMode::kInterp && !inside) {
      continue;  // filled by the edge fits below
    }
    double acc = 0.0;
    if (inside) {
      const double* xi = x.data() + (i - half);
      for (long j = 0; j < w; ++j) {
        acc += centre[static_cast<std::size_t>(j)] * xi[j];
      }
    } else {
      for (long j = 0; j < w; ++j) {
        const long k = padIndex(i - half + j, n, options.mode);
        const double xv = k < 0 ? options.cval : x[static_cast<std::size_t>(k)];
        acc += centre[static_cast<std::size_t>(j)] * xv;
      }
    }
    y[static_cast<std::size_t>(i)] = acc;
  }
  if (options.mode == SavgolMode::kInterp) {
    // Edges: the fit over the first (last) window evaluated at each of its first (last) half
    // samples, which is what scipy's _fit_edge does with np.polyfit/np.polyder/np.polyval.
    for (long p = 0; p < half; ++p) {
      const std::vector<double> wl = fitWeights(options.window, options.order, options.deriv,
                                                options.delta, static_cast<int>(p));
      const std::vector<double> wr = fitWeights(options.window, options.order, options.deriv,
                                                options.delta, static_cast<int>(w - 1 - p));
      double left = 0.0;
      double right = 0.0;
      for (long j = 0; j < w; ++j) {
        left += wl[static_cast<std::size_t>(j)] * x[static_cast<std::size_t>(j)];
        right += wr[static_cast<std::size_t>(j)] * x[static_cast<std::size_t>(n - w + j)];
      }
      y[static_cast<std::size_t>(p)] = left;
      y[static_cast<std::size_t>(n - 1 - p)] = right;
    }
  }
  return y;
}

StreamingSavgol::StreamingSavgol(int window, int order, int deriv, double delta)
    : window_(window), order_(order), deriv_(deriv), delta_(delta) {
  checkOptions(window, order, deriv, delta);
  start_.reserve(static_cast<std::size_t>(window));
  coeffs_.reserve(static_cast<std::size_t>(window) * static_cast<std::size_t>(window + 1) / 2);
  for (int n = 1; n <= window; ++n) {
    start_.push_back(coeffs_.size());
    const std::vector<double> w = fitWeights(n, std::min(order, n - 1), deriv, delta, n - 1);
    coeffs_.insert(coeffs_.end(), w.begin(), w.end());
  }
  ring_.assign(2 * static_cast<std::size_t>(window), 0.0);
}

StreamingSavgol::StreamingSavgol(const SavgolOptions& options)
    : StreamingSavgol(options.window, options.order, options.deriv, options.delta) {}

double StreamingSavgol::push(double x) noexcept {
  ring_[static_cast<std::size_t>(head_)] = x;
  ring_[static_cast<std::size_t>(head_ + window_)] = x;
  if (count_ < window_) {
    ++count_;
  }
  // The newest count_ samples, oldest first, end at ring_[head_ + window_].
  const double* xs = ring_.data() + (head_ + window_ - count_ + 1);
  const double* w = coeffs_.data() + start_[static_cast<std::size_t>(count_ - 1)];
  double acc = 0.0;
  for (int j = 0; j < count_; ++j) {
    acc += w[j] * xs[j];
  }
  head_ = head_ + 1 == window_ ? 0 : head_ + 1;
  value_ = acc;
  return acc;
}

void StreamingSavgol::reset() noexcept {
  head_ = 0;
  count_ = 0;
  value_ = 0.0;
  for (double& v : ring_) {
    v = 0.0;
  }
}

}  // namespace petmoco::filter
