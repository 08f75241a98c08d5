// SPDX-License-Identifier: MIT
// A strict little parser for the simulator's URScript subset; everything else is an error.
#include "petmoco/ursim/script.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <vector>

namespace petmoco::ursim {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

struct Arg {
  std::string name;  // empty for positional
  bool is_vector = false;
  std::vector<double> values;
};

class Parser {
 public:
  explicit Parser(std::string_view s) : s_(s) {}

  void skipWs() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  bool eat(char c) {
    skipWs();
    if (i_ < s_.size() && s_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  bool ident(std::string& out) {
    skipWs();
    const std::size_t b = i_;
    while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_'))
      ++i_;
    out.assign(s_.substr(b, i_ - b));
    return !out.empty() && !std::isdigit(static_cast<unsigned char>(out[0]));
  }
  bool number(double& v) {
    skipWs();
    const std::size_t b = i_;
    if (i_ < s_.size() && (s_[i_] == '-' || s_[i_] == '+')) ++i_;
    bool digits = false;
    while (i_ < s_.size() && (std::isdigit(static_cast<unsigned char>(s_[i_])) || s_[i_] == '.')) {
      digits = digits || s_[i_] != '.';
      ++i_;
    }
    if (i_ < s_.size() && (s_[i_] == 'e' || s_[i_] == 'E')) {
      ++i_;
      if (i_ < s_.size() && (s_[i_] == '-' || s_[i_] == '+')) ++i_;
      while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
    }
    if (!digits) return false;
    const std::string text(s_.substr(b, i_ - b));
    char* end = nullptr;
    v = std::strtod(text.c_str(), &end);
    return end == text.c_str() + text.size() && std::isfinite(v);
  }
  bool arg(Arg& a) {
    skipWs();
    const std::size_t save = i_;
    std::string name;
    if (ident(name) && eat('=')) {
      a.name = name;
    } else {
      i_ = save;
    }
    if (eat('[')) {
      a.is_vector = true;
      if (eat(']')) return true;
      do {
        double v;
        if (!number(v)) return false;
        a.values.push_back(v);
      } while (eat(','));
      return eat(']');
    }
    double v;
    if (!number(v)) return false;
    a.values.push_back(v);
    return true;
  }
  bool atEnd() {
    skipWs();
    return i_ == s_.size();
  }

 private:
  std::string_view s_;
  std::size_t i_ = 0;
};

}  // namespace

bool parseScriptLine(std::string_view line, ScriptCommand& out, std::string& error) {
  const std::string_view s = trim(line);
  out = ScriptCommand{};
  if (s.empty() || s.front() == '#') {
    out.kind = ScriptKind::kEmpty;
    return true;
  }
  if (s == "power on") {
    out.kind = ScriptKind::kPowerOn;
    return true;
  }
  if (s == "power off") {
    out.kind = ScriptKind::kPowerOff;
    return true;
  }
  if (s == "set unlock protective stop") {
    out.kind = ScriptKind::kUnlockProtectiveStop;
    return true;
  }
  Parser p(s);
  std::string fn;
  if (!p.ident(fn) || !p.eat('(')) {
    error = "not a supported URScript statement: '" + std::string(s) + "'";
    return false;
  }
  // Argument names in positional order, per function.
  std::vector<std::string> names;
  std::size_t required = 0;
  if (fn == "speedl") {
    out.kind = ScriptKind::kSpeedL;
    names = {"xd", "a", "t", "aRot"};
    required = 2;
  } else if (fn == "speedj") {
    out.kind = ScriptKind::kSpeedJ;
    names = {"qd", "a", "t"};
    required = 2;
  } else if (fn == "stopl") {
    out.kind = ScriptKind::kStopL;
    names = {"a", "aRot"};
    required = 1;
  } else if (fn == "movej") {
    out.kind = ScriptKind::kMoveJ;
    names = {"q", "a", "v", "t", "r"};
    required = 1;
  } else if (fn == "stopj") {
    out.kind = ScriptKind::kStopJ;
    names = {"a"};
    required = 1;
  } else {
    error = "unsupported URScript function '" + fn +
            "' (the simulator runs speedl, stopl, speedj, stopj, movej only)";
    return false;
  }
  std::vector<Arg> args;
  if (!p.eat(')')) {
    do {
      Arg a;
      if (!p.arg(a)) {
        error = "malformed argument " + std::to_string(args.size() + 1) + " of " + fn;
        return false;
      }
      args.push_back(std::move(a));
    } while (p.eat(','));
    if (!p.eat(')')) {
      error = "missing ')' in " + fn;
      return false;
    }
  }
  if (!p.atEnd()) {
    error = "trailing text after " + fn + "(...)";
    return false;
  }
  std::vector<const Arg*> slot(names.size(), nullptr);
  bool keyword_seen = false;
  for (std::size_t k = 0; k < args.size(); ++k) {
    std::size_t idx = names.size();
    if (args[k].name.empty()) {
      if (keyword_seen) {
        error = "positional argument after a keyword argument in " + fn;
        return false;
      }
      idx = k;
    } else {
      keyword_seen = true;
      for (std::size_t n = 0; n < names.size(); ++n) {
        if (names[n] == args[k].name) idx = n;
      }
    }
    if (idx >= names.size() || slot[idx] != nullptr) {
      error = "unexpected argument '" +
              (args[k].name.empty() ? std::to_string(k + 1) : args[k].name) + "' to " + fn;
      return false;
    }
    slot[idx] = &args[k];
  }
  for (std::size_t n = 0; n < required; ++n) {
    if (slot[n] == nullptr) {
      error = fn + " needs argument '" + names[n] + "'";
      return false;
    }
  }
  const bool vector_first = out.kind == ScriptKind::kSpeedL || out.kind == ScriptKind::kSpeedJ ||
                            out.kind == ScriptKind::kMoveJ;
  for (std::size_t n = 0; n < names.size(); ++n) {
    if (slot[n] == nullptr) continue;
    const bool want_vector = vector_first && n == 0;
    if (slot[n]->is_vector != want_vector || (want_vector && slot[n]->values.size() != 6)) {
      error = fn + ": argument '" + names[n] + "' must be " +
              (want_vector ? "a list of 6 numbers" : "a number");
      return false;
    }
  }
  std::size_t next = 0;
  if (vector_first) {
    for (std::size_t i = 0; i < 6; ++i) out.vector[i] = slot[0]->values[i];
    next = 1;
  }
  if (out.kind == ScriptKind::kMoveJ) {
    // URScript defaults a = 1.4 rad/s^2, v = 1.05 rad/s; with t the move takes t.
    out.a = slot[1] != nullptr ? slot[1]->values[0] : 1.4;
    out.v = slot[2] != nullptr ? slot[2]->values[0] : 1.05;
    out.t = slot[3] != nullptr ? slot[3]->values[0] : 0.0;
    out.has_t = out.t > 0.0;
    if (out.a <= 0.0 || out.v <= 0.0 || out.t < 0.0) {
      error = "movej: a and v must be positive, t not negative";
      return false;
    }
    if (slot[4] != nullptr && slot[4]->values[0] != 0.0) {
      error = "movej: blend radius r is not supported";
      return false;
    }
    return true;
  }
  out.a = slot[next]->values[0];
  if (out.a <= 0.0) {
    error = fn + ": acceleration must be positive";
    return false;
  }
  if (out.kind == ScriptKind::kSpeedL || out.kind == ScriptKind::kSpeedJ) {
    if (slot[2] != nullptr) {
      out.t = slot[2]->values[0];
      out.has_t = out.t > 0.0;
      if (out.t < 0.0) {
        error = fn + ": time must not be negative";
        return false;
      }
    }
    if (out.kind == ScriptKind::kSpeedL && slot[3] != nullptr) out.a_rot = slot[3]->values[0];
  } else if (out.kind == ScriptKind::kStopL && slot[1] != nullptr) {
    out.a_rot = slot[1]->values[0];
  }
  if (out.a_rot < 0.0) {
    error = fn + ": aRot must not be negative";
    return false;
  }
  return true;
}

}  // namespace petmoco::ursim
