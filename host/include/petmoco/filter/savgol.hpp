// SPDX-License-Identifier: MIT
// Savitzky-Golay smoothing and differentiation, matching scipy.signal.savgol_filter, and a causal
// form.
#pragma once

#include <cstddef>
#include <vector>

namespace petmoco::filter {

/// How savgolFilter() treats the signal's edges (the `mode` of scipy.signal.savgol_filter).
enum class SavgolMode {
  kInterp,    ///< Edges: the polynomial fit of the first/last window evaluated at each edge sample.
  kMirror,    ///< Pad by reflection about the edge sample, not repeating it (..3 2 | 1 2 3..).
  kNearest,   ///< Pad by repeating the edge sample.
  kConstant,  ///< Pad with `cval`.
  kWrap,      ///< Pad periodically.
};

/// Options of savgolFilter(), named and defaulted as scipy's arguments (defaults: the paper's
/// 17/4).
struct SavgolOptions {
  int window = 17;     ///< Window length in samples: odd, > order.
  int order = 4;       ///< Polynomial order, >= 0.
  int deriv = 0;       ///< Derivative order, >= 0 (0 smooths; deriv > order gives zeros, as scipy).
  double delta = 1.0;  ///< Sample spacing; the result is scaled by 1/delta^deriv.
  SavgolMode mode = SavgolMode::kInterp;
  double cval = 0.0;  ///< Pad value for kConstant.
};

/// Like scipy.signal.savgol_filter(x, window, order, deriv, delta, mode=mode, cval=cval) on one
/// axis. Even windows are rejected (scipy >= 1.11's even-window semantics are not implemented).
/// @throws petmoco::ConfigError on invalid options, or for kInterp when x.size() < window.
std::vector<double> savgolFilter(const std::vector<double>& x, const SavgolOptions& options);

/// Like scipy.signal.savgol_coeffs(window, order, deriv, delta, pos, use='dot'): weights w such
/// that sum_j w[j]·x[j] is the deriv-th derivative, at sample `pos` of the window, of the
/// least-squares polynomial of degree `order` through x[0..window-1]. pos < 0 means the centre
/// (window/2).
/// @throws petmoco::ConfigError on invalid arguments (pos must be in [0, window)).
std::vector<double> savgolCoeffs(int window, int order, int deriv = 0, double delta = 1.0,
                                 int pos = -1);

/// Causal (streaming) Savitzky-Golay: each push() fits a polynomial over the newest `window`
/// samples and returns its value (or derivative) at the newest sample, i.e. savgolCoeffs(...,
/// pos=window-1) applied to the last window. This is exactly what scipy's 'interp' mode gives at
/// the last sample of a record, with no look-ahead delay but a higher noise gain than the centred
/// filter. Until `window` samples have arrived, the fit uses all samples so far with order
/// min(order, count-1) (a single sample gives itself for deriv 0 and 0 for derivatives).
/// All coefficient tables and the ring buffer are allocated in the constructor; push() does not
/// allocate, lock or throw.
class StreamingSavgol {
 public:
  /// @throws petmoco::ConfigError on invalid options (same rules as savgolCoeffs()).
  StreamingSavgol(int window, int order, int deriv = 0, double delta = 1.0);
  /// Uses window, order, deriv and delta of `options` (mode and cval do not apply).
  explicit StreamingSavgol(const SavgolOptions& options);

  /// Adds the newest sample and returns the current estimate at that sample.
  double push(double x) noexcept;
  /// The estimate returned by the last push() (0 before the first).
  double value() const noexcept { return value_; }
  /// True once `window` samples have arrived (the estimate is then the full-order fit).
  bool ready() const noexcept { return count_ >= window_; }
  /// Forgets all samples (does not allocate).
  void reset() noexcept;

  int window() const noexcept { return window_; }
  int order() const noexcept { return order_; }
  int deriv() const noexcept { return deriv_; }
  double delta() const noexcept { return delta_; }
  /// Samples the estimate lags a centred fit by: (window-1)/2 of look-ahead it does not use.
  /// (The streaming estimate itself is evaluated at the newest sample; its delay for smooth signals
  /// is ~0, at the cost of noise gain; see docs/filters.md.)
  double centredFilterDelaySamples() const noexcept { return 0.5 * (window_ - 1); }

 private:
  int window_;
  int order_;
  int deriv_;
  double delta_;
  // start_[n-1] is the offset in coeffs_ of the n-sample start-up weights (n = 1..window); the
  // last block (n = window) is the steady-state weights. Weights are in time order, oldest first.
  std::vector<std::size_t> start_;
  std::vector<double> coeffs_;
  std::vector<double>
      ring_;      // size 2*window: each sample is stored twice so a window is contiguous
  int head_ = 0;  // next write index in [0, window)
  int count_ = 0;
  double value_ = 0.0;
};

}  // namespace petmoco::filter
