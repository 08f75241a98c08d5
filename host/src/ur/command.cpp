// SPDX-License-Identifier: MIT
// URScript command checks, clamping and a fixed-decimal formatter (no printf, no allocation).
#include "petmoco/ur/command.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace petmoco::ur {
namespace {

bool allFinite(const SpeedL& s) noexcept {
  for (double v : s.twist) {
    if (!std::isfinite(v)) return false;
  }
  return std::isfinite(s.acceleration) && std::isfinite(s.time_s) &&
         std::isfinite(s.angular_acceleration);
}

double clampTo(double v, double lo, double hi, bool& clamped) noexcept {
  if (v < lo) {
    clamped = true;
    return lo;
  }
  if (v > hi) {
    clamped = true;
    return hi;
  }
  return v;
}

double limitDecel(double d, const CommandLimits& l, bool& clamped) noexcept {
  if (!(d > 0.0)) {
    clamped = true;
    return std::min(l.fallback_stop_deceleration, l.max_stop_deceleration);
  }
  return clampTo(d, 0.0, l.max_stop_deceleration, clamped);
}

// Appends characters, tracking room; the writer never runs past `cap`.
struct Writer {
  char* out;
  std::size_t cap;
  std::size_t n = 0;
  bool overflow = false;
  void put(char c) noexcept {
    if (n + 1 >= cap) {
      overflow = true;
      return;
    }
    out[n++] = c;
  }
  void put(const char* s) noexcept {
    while (*s != '\0') put(*s++);
  }
  // Fixed-point with `dec` decimals, rounded half away from zero; prints '-' for negative values
  // (including those that round to zero), as printf("%.*f") does. |v| is bounded by the limits.
  void fixed(double v, int dec) noexcept {
    static constexpr std::int64_t kPow10[] = {1,      10,      100,      1000,      10000,
                                              100000, 1000000, 10000000, 100000000, 1000000000};
    const bool neg = std::signbit(v);
    const double a = std::fabs(v);
    const std::int64_t scale = kPow10[dec];
    const auto scaled = static_cast<std::int64_t>(std::llround(a * static_cast<double>(scale)));
    const std::int64_t ip = scaled / scale;
    std::int64_t fp = scaled % scale;
    if (neg) put('-');
    char digits[24];
    int nd = 0;
    std::int64_t x = ip;
    do {
      digits[nd++] = static_cast<char>('0' + x % 10);
      x /= 10;
    } while (x > 0 && nd < 20);
    while (nd > 0) put(digits[--nd]);
    if (dec > 0) {
      put('.');
      char frac[10];
      for (int i = dec - 1; i >= 0; --i) {
        frac[i] = static_cast<char>('0' + fp % 10);
        fp /= 10;
      }
      for (int i = 0; i < dec; ++i) put(frac[i]);
    }
  }
};

// saw writes t as the literal "0.1"; one decimal when t is a multiple of 0.1, else four.
int sawTimeDecimals(double t) noexcept {
  return std::fabs(t * 10.0 - std::round(t * 10.0)) < 1e-9 ? 1 : 4;
}

}  // namespace

Command limitCommand(const Command& command, const CommandLimits& l, bool* clamped_out,
                     bool* stop_out) noexcept {
  bool clamped = false;
  bool stop = false;
  Command result = command;
  if (const auto* s = std::get_if<SpeedL>(&command)) {
    if (!allFinite(*s)) {
      stop = true;
      result = StopL{std::min(l.fallback_stop_deceleration, l.max_stop_deceleration)};
    } else {
      SpeedL c = *s;
      const double lin =
          std::sqrt(c.twist[0] * c.twist[0] + c.twist[1] * c.twist[1] + c.twist[2] * c.twist[2]);
      const double ang =
          std::sqrt(c.twist[3] * c.twist[3] + c.twist[4] * c.twist[4] + c.twist[5] * c.twist[5]);
      double scale = 1.0;
      if (lin > l.max_linear_speed) scale = std::min(scale, l.max_linear_speed / lin);
      if (ang > l.max_angular_speed) scale = std::min(scale, l.max_angular_speed / ang);
      if (scale < 1.0) {
        clamped = true;
        for (double& v : c.twist) v *= scale;
      }
      if (!(c.acceleration > 0.0)) {
        clamped = true;
        c.acceleration = std::min(l.fallback_stop_deceleration, l.max_linear_acceleration);
      }
      c.acceleration = clampTo(c.acceleration, 0.0, l.max_linear_acceleration, clamped);
      c.time_s = clampTo(c.time_s, 0.0, l.max_time_s, clamped);
      if (c.angular_acceleration < 0.0) {
        clamped = true;
        c.angular_acceleration = 0.0;
      }
      // aRot defaults to a on the robot: send it explicitly when a would exceed the angular limit.
      const double a_rot = c.angular_acceleration > 0.0 ? c.angular_acceleration : c.acceleration;
      if (a_rot > l.max_angular_acceleration) {
        clamped = true;
        c.angular_acceleration = l.max_angular_acceleration;
      }
      result = c;
    }
  } else if (const auto* sl = std::get_if<StopL>(&command)) {
    if (!std::isfinite(sl->deceleration)) {
      stop = true;
      result = StopL{std::min(l.fallback_stop_deceleration, l.max_stop_deceleration)};
    } else {
      result = StopL{limitDecel(sl->deceleration, l, clamped)};
    }
  } else if (const auto* sj = std::get_if<StopJ>(&command)) {
    if (!std::isfinite(sj->deceleration)) {
      stop = true;
      result = StopJ{std::min(l.fallback_stop_deceleration, l.max_stop_deceleration)};
    } else {
      result = StopJ{limitDecel(sj->deceleration, l, clamped)};
    }
  }
  if (clamped_out != nullptr) *clamped_out = clamped;
  if (stop_out != nullptr) *stop_out = stop;
  return result;
}

FormatResult formatCommand(const Command& command, const CommandLimits& limits,
                           const FormatOptions& options, char* out, std::size_t capacity) noexcept {
  FormatResult r{};
  const Command c = limitCommand(command, limits, &r.clamped, &r.replaced_by_stop);
  const bool saw = options.style == CommandStyle::kSawUniversalRobot;
  const int dec = saw ? 4 : std::clamp(options.decimals, 1, 9);
  const char* sep = saw ? ", " : ",";
  Writer w{out, capacity};
  if (const auto* s = std::get_if<SpeedL>(&c)) {
    w.put("speedl([");
    for (std::size_t i = 0; i < 6; ++i) {
      if (i > 0) w.put(sep);
      w.fixed(s->twist[i], dec);
    }
    w.put("]");
    w.put(sep);
    w.fixed(s->acceleration, dec);
    w.put(sep);
    w.fixed(s->time_s, saw ? sawTimeDecimals(s->time_s) : dec);
    if (s->angular_acceleration > 0.0) {
      w.put(sep);
      w.put("aRot=");
      w.fixed(s->angular_acceleration, dec);
    }
    w.put(")\n");
  } else if (const auto* sl = std::get_if<StopL>(&c)) {
    w.put("stopl(");
    w.fixed(sl->deceleration, dec);
    w.put(")\n");
  } else if (const auto* sj = std::get_if<StopJ>(&c)) {
    w.put("stopj(");
    w.fixed(sj->deceleration, dec);
    w.put(")\n");
  }
  if (w.overflow || capacity == 0) {
    if (capacity > 0) out[0] = '\0';
    r.length = 0;
    return r;
  }
  out[w.n] = '\0';
  r.length = w.n;
  return r;
}

std::string formatCommandString(const Command& command, const CommandLimits& limits,
                                const FormatOptions& options) {
  char buf[512];
  const FormatResult r = formatCommand(command, limits, options, buf, sizeof buf);
  return std::string(buf, r.length);
}

}  // namespace petmoco::ur
