// SPDX-License-Identifier: MIT
// The RTDE control program (URScript text, its recogniser) and Command -> register mapping.
#include "petmoco/ur/rtde_program.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace petmoco::ur::rtde {
namespace {

// The program, with @WATCHDOG@ and @STEP@ for the two parameters. It mirrors what ur_rtde's
// control script does for speedL (a loop that re-issues speedl with the latest registers every
// control cycle) and adds the speedl t of the real-time interface: a command older than its t
// (counted from the last change of the sequence register) is replaced by stopl, so a host that
// stops writing stops the robot like a speedl whose t ran out; the RTDE watchdog stops the
// program when the sequence register is not written at all.
constexpr std::string_view kTemplate =
    "def petmoco_rtde_control():\n"
    "  # petmoco RTDE control program: speedl/stopl/stopj from input registers (docs/ur.md)\n"
    "  rtde_set_watchdog(\"input_int_register_25\", @WATCHDOG@, \"stop\")\n"
    "  write_output_integer_register(24, -1)\n"
    "  last = read_input_integer_register(25)\n"
    "  age = 0.0\n"
    "  while True:\n"
    "    cmd = read_input_integer_register(24)\n"
    "    seq = read_input_integer_register(25)\n"
    "    if seq != last:\n"
    "      last = seq\n"
    "      age = 0.0\n"
    "    end\n"
    "    a = read_input_float_register(30)\n"
    "    if cmd == 1 and age < read_input_float_register(31):\n"
    "      xd = [read_input_float_register(24), read_input_float_register(25), "
    "read_input_float_register(26), read_input_float_register(27), read_input_float_register(28), "
    "read_input_float_register(29)]\n"
    "      speedl(xd, a, @STEP@, read_input_float_register(32))\n"
    "    elif cmd == 3 and a > 0:\n"
    "      stopj(a)\n"
    "      sync()\n"
    "    elif cmd != 0 and a > 0:\n"
    "      stopl(a)\n"
    "      sync()\n"
    "    else:\n"
    "      sync()\n"
    "    end\n"
    "    write_output_integer_register(24, last)\n"
    "    age = age + @STEP@\n"
    "  end\n"
    "end\n";

std::string number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  std::string s(buf);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

std::string fill(std::string_view tmpl, const std::string& watchdog, const std::string& step) {
  std::string out;
  out.reserve(tmpl.size() + 32);
  for (std::size_t i = 0; i < tmpl.size();) {
    if (tmpl.substr(i, 10) == "@WATCHDOG@") {
      out += watchdog;
      i += 10;
    } else if (tmpl.substr(i, 6) == "@STEP@") {
      out += step;
      i += 6;
    } else {
      out += tmpl[i++];
    }
  }
  return out;
}

// Reads the number at text[pos...] (digits, '.', 'e', '-', '+').
bool readNumber(std::string_view text, std::size_t& pos, double& value) {
  std::size_t end = pos;
  while (end < text.size() &&
         (std::isdigit(static_cast<unsigned char>(text[end])) || text[end] == '.' ||
          text[end] == 'e' || text[end] == '-' || text[end] == '+')) {
    ++end;
  }
  if (end == pos || end - pos > 32) return false;
  const std::string token(text.substr(pos, end - pos));
  char* stop = nullptr;
  value = std::strtod(token.c_str(), &stop);
  if (stop != token.c_str() + token.size() || !std::isfinite(value)) return false;
  pos = end;
  return true;
}

std::string normalise(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t nl = text.find('\n', start);
    if (nl == std::string_view::npos) nl = text.size();
    std::string_view line = text.substr(start, nl - start);
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) {
      line.remove_suffix(1);
    }
    out.append(line.data(), line.size());
    out += '\n';
    start = nl + 1;
  }
  return out;
}

}  // namespace

std::string_view controlInputRecipe() noexcept {
  return "input_int_register_24,input_int_register_25,input_double_register_24,"
         "input_double_register_25,input_double_register_26,input_double_register_27,"
         "input_double_register_28,input_double_register_29,input_double_register_30,"
         "input_double_register_31,input_double_register_32";
}

ControlRegisters toControlRegisters(const Command& command, const CommandLimits& limits,
                                    std::int32_t sequence, bool* clamped,
                                    bool* replaced_by_stop) noexcept {
  ControlRegisters r;
  r.sequence = sequence;
  const Command c = limitCommand(command, limits, clamped, replaced_by_stop);
  if (const auto* s = std::get_if<SpeedL>(&c)) {
    r.command = ControlCommand::kSpeedL;
    for (std::size_t i = 0; i < 6; ++i) r.twist[i] = s->twist[i];
    r.acceleration = s->acceleration;
    r.time_s = s->time_s;
    r.angular_acceleration =
        s->angular_acceleration > 0.0 ? s->angular_acceleration : s->acceleration;
  } else if (const auto* sl = std::get_if<StopL>(&c)) {
    r.command = ControlCommand::kStopL;
    r.acceleration = sl->deceleration;
  } else if (const auto* sj = std::get_if<StopJ>(&c)) {
    r.command = ControlCommand::kStopJ;
    r.acceleration = sj->deceleration;
  }
  return r;
}

std::string formatControlScript(double watchdog_hz, double steptime_s) {
  return fill(kTemplate, number(watchdog_hz), number(steptime_s));
}

bool parseControlScript(std::string_view raw, double& watchdog_hz, double& steptime_s) {
  const std::string text = normalise(raw);
  // Walk the template; at each placeholder read a number; everything else must match.
  std::size_t t = 0;
  std::size_t p = 0;
  double wd = 0.0;
  double step = 0.0;
  bool have_wd = false;
  bool have_step = false;
  while (t < kTemplate.size()) {
    if (kTemplate.substr(t, 10) == "@WATCHDOG@") {
      double v = 0.0;
      if (!readNumber(text, p, v)) return false;
      if (have_wd && v != wd) return false;
      wd = v;
      have_wd = true;
      t += 10;
    } else if (kTemplate.substr(t, 6) == "@STEP@") {
      double v = 0.0;
      if (!readNumber(text, p, v)) return false;
      if (have_step && v != step) return false;
      step = v;
      have_step = true;
      t += 6;
    } else {
      if (p >= text.size() || text[p] != kTemplate[t]) return false;
      ++p;
      ++t;
    }
  }
  if (p != text.size() || !have_wd || !have_step) return false;
  if (!(wd > 0.0) || !(step > 0.0) || step > 1.0) return false;
  watchdog_hz = wd;
  steptime_s = step;
  return true;
}

}  // namespace petmoco::ur::rtde
