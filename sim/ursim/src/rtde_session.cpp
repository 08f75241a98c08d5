// SPDX-License-Identifier: MIT
// RtdeSession: the controller's RTDE protocol (version 2) for one client.
#include "petmoco/ursim/rtde_session.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "petmoco/ur/rtde_variables.hpp"

namespace petmoco::ursim {
namespace {

using ur::rtde::DataType;
using ur::rtde::Direction;
using ur::rtde::PackageType;
using ur::rtde::RegisterKind;

ur::rtde::ControllerVersion versionOf(const ControllerConfig& c) {
  ur::rtde::ControllerVersion v;
  const bool e_series = c.period_s < 0.005 || c.version == ur::RtVersion::kV5_10;
  switch (c.version) {
    case ur::RtVersion::kV3_0:
      v.major = 3, v.minor = 0;
      break;
    case ur::RtVersion::kV3_2:
      v.major = 3, v.minor = 2;
      break;
    case ur::RtVersion::kV3_5:
      v.major = e_series ? 5 : 3, v.minor = e_series ? 0 : 5;
      break;
    case ur::RtVersion::kV3_10:
      v.major = e_series ? 5 : 3, v.minor = e_series ? 4 : 10;
      break;
    case ur::RtVersion::kV3_14:
      v.major = e_series ? 5 : 3, v.minor = e_series ? 9 : 14;
      break;
    case ur::RtVersion::kV5_10:
      v.major = 5, v.minor = 10;
      break;
    default:
      v.major = 1, v.minor = 8;
      break;
  }
  return v;
}

}  // namespace

bool RtdeInputOwnership::claim(std::string_view name, const void* session, bool* newly) {
  if (newly != nullptr) *newly = false;
  for (const auto& o : owners_) {
    if (o.first == name) return o.second == session;
  }
  owners_.emplace_back(std::string(name), session);
  if (newly != nullptr) *newly = true;
  return true;
}

void RtdeInputOwnership::release(std::string_view name, const void* session) {
  owners_.erase(
      std::remove_if(owners_.begin(), owners_.end(),
                     [&](const auto& o) { return o.second == session && o.first == name; }),
      owners_.end());
}

void RtdeInputOwnership::releaseAll(const void* session) {
  owners_.erase(std::remove_if(owners_.begin(), owners_.end(),
                               [session](const auto& o) { return o.second == session; }),
                owners_.end());
}

RtdeSession::RtdeSession(UrController& controller, RtdeInputOwnership* ownership)
    : controller_(controller), ownership_(ownership), scratch_(ur::rtde::kMaxPackageSize) {}

RtdeSession::~RtdeSession() {
  if (ownership_ != nullptr) ownership_->releaseAll(this);
}

void RtdeSession::queue(std::size_t n) {
  out_.insert(out_.end(), scratch_.begin(), scratch_.begin() + static_cast<long>(n));
}

void RtdeSession::message(const std::string& text, ur::rtde::MessageLevel level) {
  queue(
      ur::rtde::encodeTextMessage(scratch_.data(), scratch_.size(), text, "petmoco-ursim", level));
}

void RtdeSession::receive(const std::uint8_t* data, std::size_t n, double arrival_s) {
  while (n > 0 && !framer_.broken()) {
    const std::size_t took = framer_.push(data, n);
    data += took;
    n -= took;
    ur::rtde::PackageView p;
    while (framer_.next(p)) handle(p, arrival_s);
    if (took == 0) break;
  }
}

std::size_t RtdeSession::process(std::size_t budget, double arrival_s) {
  std::size_t spent = 0;
  ur::rtde::PackageView p;
  while (spent < budget && framer_.next(p)) {
    const auto type = static_cast<PackageType>(p.type);
    spent +=
        type == PackageType::kSetupOutputs || type == PackageType::kSetupInputs ? kSetupCost : 1;
    handle(p, arrival_s);
  }
  return spent;
}

void RtdeSession::handle(const ur::rtde::PackageView& p, double arrival_s) {
  ++stats_.packages_in;
  switch (static_cast<PackageType>(p.type)) {
    case PackageType::kRequestProtocolVersion: {
      std::uint16_t v = 0;
      const bool ok = ur::rtde::decodeUint16Payload(p, v) && v == ur::rtde::kProtocolVersion &&
                      !ur::isPre3(controller_.config().version);
      if (!ok) ++stats_.refused;
      negotiated_ = negotiated_ || ok;
      queue(ur::rtde::encodeAcceptReply(scratch_.data(), scratch_.size(),
                                        PackageType::kRequestProtocolVersion, ok));
      return;
    }
    case PackageType::kGetUrControlVersion:
      queue(ur::rtde::encodeUrControlVersion(scratch_.data(), scratch_.size(),
                                             versionOf(controller_.config())));
      return;
    case PackageType::kSetupOutputs:
      return setupOutputs(p);
    case PackageType::kSetupInputs:
      return setupInputs(p);
    case PackageType::kStart: {
      const bool ok = negotiated_ && output_recipe_.count > 0;
      if (!ok) {
        ++stats_.refused;
        message("cannot start: no output recipe configured", ur::rtde::MessageLevel::kError);
      }
      // The first package goes out with the next cycle, then one every 1/frequency.
      if (ok && !started_) phase_ = 1.0 - frequency_hz_ * controller_.config().period_s;
      started_ = started_ || ok;
      queue(ur::rtde::encodeAcceptReply(scratch_.data(), scratch_.size(), PackageType::kStart, ok));
      return;
    }
    case PackageType::kPause:
      started_ = false;
      queue(
          ur::rtde::encodeAcceptReply(scratch_.data(), scratch_.size(), PackageType::kPause, true));
      return;
    case PackageType::kDataPackage:
      return inputData(p, arrival_s);
    case PackageType::kTextMessage:
      ++stats_.text_messages_in;
      return;
  }
}

void RtdeSession::setupOutputs(const ur::rtde::PackageView& p) {
  double frequency = 0.0;
  std::string_view names;
  const double max_hz = 1.0 / controller_.config().period_s;
  std::string types;
  bool ok = negotiated_ && !started_ && ur::rtde::decodeSetupOutputsRequest(p, frequency, names) &&
            !names.empty() && names.size() <= ur::rtde::kMaxNamesBytes;
  std::string why = !negotiated_ ? "negotiate protocol version 2 first"
                    : started_   ? "setup while synchronising is not allowed; pause first"
                                 : "malformed output setup";
  std::vector<OutputField> fields;
  ur::rtde::Recipe recipe;
  if (ok && !(frequency >= 1.0 && frequency <= max_hz + 1e-9)) {
    ok = false;
    std::ostringstream os;
    os << "output frequency " << frequency << " Hz outside 1.." << max_hz << " Hz";
    why = os.str();
  }
  if (ok) {
    ur::rtde::forEachName(names, [&](std::size_t i, std::string_view name) {
      if (i > 0) types += ',';
      DataType t{};
      if (ur::rtde::lookupVariable(name, Direction::kOutput, t) && recipe.add(t)) {
        types += ur::rtde::dataTypeName(t);
        fields.push_back(OutputField{std::string(name), t});
      } else {
        types += ur::rtde::kNotFoundName;
        ok = false;
        why = "output variable '" + std::string(name) + "' not found";
      }
    });
  }
  if (ok) {
    output_recipe_ = recipe;
    output_recipe_.id = 1;
    output_fields_ = std::move(fields);
    frequency_hz_ = frequency;
  } else {
    ++stats_.refused;
    message(why, ur::rtde::MessageLevel::kError);
  }
  queue(ur::rtde::encodeSetupReply(scratch_.data(), scratch_.size(), PackageType::kSetupOutputs,
                                   ok ? output_recipe_.id : 0, types));
}

void RtdeSession::setupInputs(const ur::rtde::PackageView& p) {
  const std::string_view names(reinterpret_cast<const char*>(p.payload), p.size);
  bool ok = negotiated_ && !started_ && !names.empty() &&
            names.size() <= ur::rtde::kMaxNamesBytes && inputs_.size() < 255;
  std::string why = !negotiated_ ? "negotiate protocol version 2 first"
                    : started_   ? "setup while synchronising is not allowed; pause first"
                                 : "malformed input setup";
  std::string types;
  InputRecipe in;
  std::vector<std::string> claimed;
  if (ok) {
    ur::rtde::forEachName(names, [&](std::size_t i, std::string_view name) {
      if (i > 0) types += ',';
      DataType t{};
      if (!ur::rtde::lookupVariable(name, Direction::kInput, t) || !in.recipe.add(t)) {
        types += ur::rtde::kNotFoundName;
        ok = false;
        why = "input variable '" + std::string(name) + "' not found";
        return;
      }
      bool newly = false;
      if (ownership_ != nullptr && !ownership_->claim(name, this, &newly)) {
        types += ur::rtde::kInUseName;
        ok = false;
        why = "input variable '" + std::string(name) + "' is in use by another client";
        return;
      }
      if (newly) claimed.emplace_back(name);
      types += ur::rtde::dataTypeName(t);
      InputField f{t, false, RegisterKind::kInt, 0};
      Direction d;
      std::size_t index = 0;
      if (ur::rtde::parseRegisterName(name, d, f.kind, index)) {
        f.is_register = true;
        f.index = static_cast<std::uint8_t>(index);
      }
      in.fields.push_back(f);
    });
  }
  std::uint8_t id = 0;
  if (ok) {
    id = static_cast<std::uint8_t>(inputs_.size() + 1);
    in.recipe.id = id;
    inputs_.push_back(std::move(in));
  } else {
    ++stats_.refused;
    if (ownership_ != nullptr) {
      for (const std::string& name : claimed) ownership_->release(name, this);  // this setup's
    }
    message(why, ur::rtde::MessageLevel::kError);
  }
  queue(ur::rtde::encodeSetupReply(scratch_.data(), scratch_.size(), PackageType::kSetupInputs, id,
                                   types));
}

void RtdeSession::inputData(const ur::rtde::PackageView& p, double arrival_s) {
  if (p.size < 1 || p.payload[0] == 0 || p.payload[0] > inputs_.size()) {
    ++stats_.bad_input_packages;
    return;
  }
  const InputRecipe& in = inputs_[p.payload[0] - 1u];
  ur::rtde::DataReader r;
  if (!r.bind(in.recipe, p)) {
    ++stats_.bad_input_packages;
    return;
  }
  writes_.clear();
  for (std::size_t i = 0; i < in.fields.size(); ++i) {
    const InputField& f = in.fields[i];
    if (!f.is_register) continue;  // speed slider, analog/digital outputs: accepted, not modelled
    RegisterWrite w;
    w.kind = f.kind;
    w.index = f.index;
    w.value = f.kind == RegisterKind::kDouble ? r.getDouble(i) : static_cast<double>(r.getInt(i));
    writes_.push_back(w);
  }
  controller_.submitRegisterWrites(writes_.data(), writes_.size(), arrival_s);
  ++stats_.input_packages;
}

void RtdeSession::writeOutputField(ur::rtde::DataWriter& w, std::size_t i) const {
  const ur::RobotState& s = controller_.state();
  const RtdeRegisters& regs = controller_.registers();
  const std::string& n = output_fields_[i].name;
  const auto vec = [&](const std::array<double, 6>& v) { w.setVector(i, v.data()); };
  if (n == "timestamp") return w.setDouble(i, s.time_s);
  if (n == "target_q") return vec(s.q_target);
  if (n == "target_qd") return vec(s.qd_target);
  if (n == "actual_q") return vec(s.q_actual);
  if (n == "actual_qd") return vec(s.qd_actual);
  if (n == "actual_TCP_pose") return vec(s.tcp_pose);
  if (n == "actual_TCP_speed") return vec(s.tcp_speed);
  if (n == "target_TCP_pose") return vec(s.tcp_pose_target);
  if (n == "target_TCP_speed") return vec(s.tcp_speed_target);
  if (n == "joint_temperatures") return vec(s.motor_temperatures);
  if (n == "actual_digital_input_bits") return w.setUint64(i, s.digital_input_bits);
  if (n == "robot_mode") return w.setInt(i, s.robot_mode);
  if (n == "safety_mode") return w.setInt(i, s.safety_mode);
  if (n == "safety_status") return w.setInt(i, s.safety_status);
  if (n == "speed_scaling" || n == "target_speed_fraction") return w.setDouble(i, s.speed_scaling);
  if (n == "runtime_state") return w.setInt(i, controller_.runtimeState());
  if (n == "joint_mode") {
    std::int64_t m[6];
    for (std::size_t k = 0; k < 6; ++k) m[k] = s.joint_modes[k];
    return w.setIntVector(i, m);
  }
  Direction d;
  RegisterKind kind;
  std::size_t index = 0;
  if (ur::rtde::parseRegisterName(n, d, kind, index)) {
    const bool in = d == Direction::kInput;
    switch (kind) {
      case RegisterKind::kInt:
        return w.setInt(i, in ? regs.input_int[index] : regs.output_int[index]);
      case RegisterKind::kDouble:
        return w.setDouble(i, in ? regs.input_double[index] : regs.output_double[index]);
      case RegisterKind::kBit:
        return w.setInt(i, (in ? regs.input_bit[index] : regs.output_bit[index]) ? 1 : 0);
    }
  }
  // Variables the simulator does not model (currents, voltages, analog I/O...) read zero.
}

void RtdeSession::onCycle() {
  if (!started_ || framer_.broken()) return;
  phase_ += frequency_hz_ * controller_.config().period_s;
  if (phase_ < 1.0 - 1e-9) return;
  phase_ -= 1.0;
  if (phase_ > 1.0) phase_ = 0.0;
  ur::rtde::DataWriter w(scratch_.data(), scratch_.size(), output_recipe_);
  for (std::size_t i = 0; i < output_fields_.size(); ++i) writeOutputField(w, i);
  queue(w.finish());
  ++stats_.data_packages_out;
}

}  // namespace petmoco::ursim
