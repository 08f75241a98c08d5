// SPDX-License-Identifier: MIT
// The controller's RTDE side: registers, def ... end program assembly, petmoco's RTDE control
// program (rtde_program.hpp) as the controller executes it, and the RTDE watchdog.
#include <cmath>
#include <sstream>

#include "petmoco/ur/rtde_program.hpp"
#include "petmoco/ursim/controller.hpp"

namespace petmoco::ursim {
namespace {

namespace reg = ur::rtde::control_register;
using ur::rtde::RegisterKind;

constexpr std::size_t kMaxProgramBytes = 65536;

std::string_view trimRight(std::string_view s) noexcept {
  while (!s.empty() &&
         (s.back() == '\r' || s.back() == '\n' || s.back() == ' ' || s.back() == '\t'))
    s.remove_suffix(1);
  return s;
}

}  // namespace

void RtdeRegisters::apply(const RegisterWrite& w, double t) noexcept {
  switch (w.kind) {
    case RegisterKind::kInt:
      if (w.index < input_int.size()) {
        input_int[w.index] = static_cast<std::int32_t>(w.value);
        input_int_time[w.index] = t;
      }
      break;
    case RegisterKind::kDouble:
      if (w.index < input_double.size()) {
        input_double[w.index] = w.value;
        input_double_time[w.index] = t;
      }
      break;
    case RegisterKind::kBit:
      if (w.index < input_bit.size()) {
        input_bit[w.index] = w.value != 0.0;
        input_bit_time[w.index] = t;
      }
      break;
  }
}

double RtdeRegisters::lastWrite(RegisterKind kind, std::size_t index) const noexcept {
  switch (kind) {
    case RegisterKind::kInt:
      return index < input_int_time.size() ? input_int_time[index] : kNever;
    case RegisterKind::kDouble:
      return index < input_double_time.size() ? input_double_time[index] : kNever;
    case RegisterKind::kBit:
      return index < input_bit_time.size() ? input_bit_time[index] : kNever;
  }
  return kNever;
}

void UrController::submitRegisterWrites(const RegisterWrite* writes, std::size_t n,
                                        double arrival_s) {
  if (n == 0) return;
  const double t = std::isnan(arrival_s) ? time_ : arrival_s;
  pending_writes_.push_back(
      PendingWrites{t + config_.command_latency_s, std::vector<RegisterWrite>(writes, writes + n)});
}

void UrController::applyRegisterWrites() {
  while (!pending_writes_.empty() && time_ > pending_writes_.front().due + 1e-9) {
    const PendingWrites& p = pending_writes_.front();
    for (const RegisterWrite& w : p.writes) registers_.apply(w, p.due);
    pending_writes_.pop_front();
  }
}

int UrController::runtimeState() const noexcept {
  return control_.running || program_ != Program::kNone ? 2 : 1;
}

bool UrController::collectProgramLine(std::string_view raw, double arrival_s) {
  const std::string_view line = trimRight(raw);
  if (!collecting_program_) {
    if (line.rfind("def ", 0) != 0 && line.rfind("sec ", 0) != 0) return false;
    collecting_program_ = true;
    program_text_.assign(line.data(), line.size());
    program_text_ += '\n';
    return true;
  }
  if (!line.empty() && line != "end" && line.front() != ' ' && line.front() != '\t') {
    // A body line must be indented: a statement in column 1 means the program had no "end".
    collecting_program_ = false;
    const std::string first = program_text_.substr(0, program_text_.find('\n'));
    program_text_.clear();
    reject(first, "program without 'end'");
    return false;  // the line itself is a statement of its own
  }
  program_text_.append(line.data(), line.size());
  program_text_ += '\n';
  if (line == "end") {  // "end" in column 1 closes the program
    collecting_program_ = false;
    pending_.push_back(Pending{arrival_s + config_.command_latency_s, std::move(program_text_)});
    program_text_.clear();
  } else if (program_text_.size() > kMaxProgramBytes) {
    collecting_program_ = false;
    const std::string first = program_text_.substr(0, program_text_.find('\n'));
    program_text_.clear();
    reject(first, "program longer than 64 KiB");
  }
  return true;
}

void UrController::startProgram(const std::string& text) {
  const std::string first = text.substr(0, text.find('\n'));
  double watchdog_hz = 0.0;
  double steptime = 0.0;
  if (text.rfind("sec ", 0) == 0) {
    return reject(first, "secondary programs are not simulated");
  }
  if (!ur::rtde::parseControlScript(text, watchdog_hz, steptime)) {
    return reject(first,
                  "def programs are not interpreted (the simulator runs only petmoco's RTDE "
                  "control program)");
  }
  if (emergency_stop_) return reject(first, "robot is emergency stopped");
  if (protective_stop_) return reject(first, "robot is protective stopped");
  if (power_ != Power::kRunning) return reject(first, "robot is not running (power off or brakes)");
  ++accepted_;
  abortProgram();  // a new program replaces the running one
  control_ = ControlProgramState{};
  control_.running = true;
  control_.steptime_s = steptime;
  control_.last_sequence = registers_.input_int[reg::kSequence];
  registers_.output_int[reg::kAcknowledge] = -1;
  watchdog_ = RtdeWatchdog{};
  watchdog_.armed = true;
  watchdog_.kind = RegisterKind::kInt;
  watchdog_.index = reg::kSequence;
  watchdog_.min_frequency_hz = watchdog_hz;
  watchdog_.action = RtdeWatchdog::Action::kStop;
  watchdog_.armed_at_s = time_;
  std::ostringstream os;
  os << "program petmoco_rtde_control started (watchdog " << watchdog_hz
     << " Hz on input_int_register_25, steptime " << steptime << " s)";
  logLine(os.str());
}

void UrController::stopControlProgram(const char* why) {
  logLine(std::string("RTDE control program stopped: ") + why);
  abortProgram();
}

void UrController::runControlProgram(double /*dt*/) {
  // The RTDE watchdog: no write of its register within 1/min_frequency stops the program.
  if (watchdog_.armed && watchdog_.min_frequency_hz > 0.0) {
    const double last =
        std::max(registers_.lastWrite(watchdog_.kind, watchdog_.index), watchdog_.armed_at_s);
    const double limit = 1.0 / watchdog_.min_frequency_hz;
    if (time_ - last > limit + 1e-9 && watchdog_.action != RtdeWatchdog::Action::kIgnore) {
      std::ostringstream os;
      os << "RTDE watchdog: no update of input_int_register_" << watchdog_.index << " for "
         << (time_ - last) * 1e3 << " ms (minimum " << watchdog_.min_frequency_hz << " Hz)";
      stopControlProgram(os.str().c_str());
      return;
    }
  }
  // A stopl/stopj blocks the script until the robot is at rest (the sync() after it is not
  // modelled: the next iteration runs in the cycle after the robot came to rest).
  if (program_ == Program::kStopL || program_ == Program::kStopJ) return;
  ++control_.cycles;
  const std::int32_t cmd = registers_.input_int[reg::kCommand];
  const std::int32_t seq = registers_.input_int[reg::kSequence];
  if (seq != control_.last_sequence) {
    control_.last_sequence = seq;
    control_.age_s = 0.0;
  }
  const double a = registers_.input_double[reg::kAcceleration];
  if (cmd == static_cast<std::int32_t>(ur::rtde::ControlCommand::kSpeedL) &&
      control_.age_s < registers_.input_double[reg::kTime]) {
    ScriptCommand c;
    c.kind = ScriptKind::kSpeedL;
    bool finite = std::isfinite(a) && a > 0.0;
    for (std::size_t i = 0; i < 6; ++i) {
      c.vector[i] = registers_.input_double[reg::kTwist + i];
      finite = finite && std::isfinite(c.vector[i]);
    }
    c.a = a;
    c.a_rot = registers_.input_double[reg::kAngularAcceleration];
    finite = finite && std::isfinite(c.a_rot) && c.a_rot >= 0.0;
    if (!finite) {
      stopControlProgram("speedl with invalid register values (runtime error)");
      return;
    }
    c.t = control_.steptime_s;
    c.has_t = true;
    startMotion(c);
  } else if (cmd == static_cast<std::int32_t>(ur::rtde::ControlCommand::kStopJ) && a > 0.0 &&
             std::isfinite(a)) {
    ScriptCommand c;
    c.kind = ScriptKind::kStopJ;
    c.a = a;
    startMotion(c);
  } else if (cmd != static_cast<std::int32_t>(ur::rtde::ControlCommand::kNone) && a > 0.0 &&
             std::isfinite(a)) {
    ScriptCommand c;
    c.kind = ScriptKind::kStopL;
    c.a = a;
    startMotion(c);
  }
  registers_.output_int[reg::kAcknowledge] = control_.last_sequence;
  control_.age_s += control_.steptime_s;
}

}  // namespace petmoco::ursim
