// SPDX-License-Identifier: MIT
// Causal moving average with a running sum re-summed once per window.
#include "petmoco/filter/moving_average.hpp"

#include <string>

#include "petmoco/error.hpp"

namespace petmoco::filter {

MovingAverage::MovingAverage(int window) : window_(window) {
  if (window < 1) {
    throw ConfigError("moving average: window = " + std::to_string(window) + " must be >= 1");
  }
  ring_.assign(static_cast<std::size_t>(window), 0.0);
}

double MovingAverage::push(double x) noexcept {
  const double old = ring_[static_cast<std::size_t>(head_)];
  ring_[static_cast<std::size_t>(head_)] = x;
  if (count_ < window_) {
    ++count_;
    sum_ += x;
  } else {
    sum_ += x - old;
  }
  head_ = head_ + 1 == window_ ? 0 : head_ + 1;
  if (head_ == 0 && count_ == window_) {
    // Once per window: re-sum exactly so the running sum carries no accumulated rounding.
    double s = 0.0;
    for (const double v : ring_) {
      s += v;
    }
    sum_ = s;
  }
  value_ = sum_ / count_;
  return value_;
}

void MovingAverage::reset() noexcept {
  head_ = 0;
  count_ = 0;
  sum_ = 0.0;
  value_ = 0.0;
  for (double& v : ring_) {
    v = 0.0;
  }
}

std::vector<double> movingAverage(const std::vector<double>& x, int window) {
  MovingAverage filter(window);
  std::vector<double> y;
  y.reserve(x.size());
  for (const double v : x) {
    y.push_back(filter.push(v));
  }
  return y;
}

}  // namespace petmoco::filter
