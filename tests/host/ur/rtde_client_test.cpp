// SPDX-License-Identifier: MIT
// RtdeClient against a scripted controller that answers with packages from the RTDE guide's
// tables (rtde_reference_packages.hpp): the handshake bytes, every refusal, state decoding,
// missed cycles, text messages, framing errors and the command registers it writes.
#include "petmoco/ur/rtde_client.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "petmoco/error.hpp"
#include "rtde_fake_stream.hpp"
#include "rtde_reference_packages.hpp"

namespace {

namespace ref = petmoco::test::rtde_ref;
using petmoco::test::FakeRtdeStream;
using petmoco::ur::RtdeClient;
using Bytes = std::vector<std::uint8_t>;

// The types of RtdeClient::outputRecipe() as the RTDE guide lists them, written out here.
constexpr const char* kOutputTypes =
    "DOUBLE,VECTOR6D,VECTOR6D,VECTOR6D,VECTOR6D,VECTOR6D,VECTOR6D,VECTOR6D,VECTOR6D,UINT64,"
    "VECTOR6D,INT32,VECTOR6INT32,INT32,INT32,DOUBLE,UINT32,INT32";
constexpr const char* kInputTypes =
    "INT32,INT32,DOUBLE,DOUBLE,DOUBLE,DOUBLE,DOUBLE,DOUBLE,DOUBLE,DOUBLE,DOUBLE";

struct Script {
  bool accept_version = true;
  std::string output_types = kOutputTypes;
  std::string input_types = kInputTypes;
  std::uint8_t input_id = 5;
  bool answer_start = true;
  std::uint32_t major = 5, minor = 10;
  std::vector<Bytes> requests;
};

FakeRtdeStream::Package answer(Script& s, const FakeRtdeStream::Package& p) {
  s.requests.push_back(p);
  switch (p[2]) {
    case ref::kV:
      return ref::acceptReply(ref::kV, s.accept_version);
    case ref::kv:
      return ref::urControlVersion(s.major, s.minor, 3, 123);
    case ref::kO: {
      Bytes b = ref::textMessage("setting up outputs", "controller", 3);  // noise in between
      const Bytes r = ref::setupReply(ref::kO, 1, s.output_types);
      b.insert(b.end(), r.begin(), r.end());
      return b;
    }
    case ref::kI:
      return ref::setupReply(ref::kI, s.input_id, s.input_types);
    case ref::kS:
      return s.answer_start ? ref::acceptReply(ref::kS, true) : Bytes{};
    case ref::kP:
      return ref::acceptReply(ref::kP, true);
    default:
      return {};
  }
}

Bytes dataPackage(double t, double x, std::int32_t robot_mode, std::uint32_t runtime,
                  std::int32_t ack) {
  ref::Package p(ref::kU);
  p.u8(1).f64(t);
  for (int f = 0; f < 8; ++f) {  // target_q ... target_TCP_speed: 8 x VECTOR6D
    for (int i = 0; i < 6; ++i) p.f64(x + f + 0.1 * i);
  }
  p.u64(0x8000000000000005ull);                     // actual_digital_input_bits
  for (int i = 0; i < 6; ++i) p.f64(30.0 + i);      // joint_temperatures
  p.i32(robot_mode);                                // robot_mode
  for (int i = 0; i < 6; ++i) p.i32(253);           // joint_mode
  p.i32(1).i32(1).f64(0.75).u32(runtime).i32(ack);  // safety mode/status, scaling, runtime, ack
  return p.finish();
}

TEST(RtdeClient, HandshakeSendsTheGuidesPackagesInOrder) {
  FakeRtdeStream stream;
  Script s;
  stream.responder = [&](const FakeRtdeStream::Package& p) { return answer(s, p); };
  petmoco::ur::RtdeClientConfig cfg;
  cfg.frequency_hz = 500.0;
  RtdeClient client(stream, cfg);
  ASSERT_NO_THROW(client.setup());
  ASSERT_EQ(s.requests.size(), 5u);
  EXPECT_EQ(s.requests[0], ref::requestProtocolVersion(2));
  EXPECT_EQ(s.requests[1], ref::getUrControlVersion());
  EXPECT_EQ(s.requests[2], ref::setupOutputs(500.0, std::string(RtdeClient::outputRecipe())));
  EXPECT_EQ(s.requests[3], ref::setupInputs(std::string(petmoco::ur::rtde::controlInputRecipe())));
  EXPECT_EQ(s.requests[4], ref::start());
  EXPECT_EQ(client.controllerVersion().major, 5u);
  EXPECT_EQ(client.controllerVersion().minor, 10u);
  EXPECT_EQ(client.controllerVersion().build, 123u);
  EXPECT_STREQ(client.lastText(), "setting up outputs");
  EXPECT_EQ(client.rtdeStats().text_messages, 1u);
}

TEST(RtdeClient, ConfigureStopsBeforeTheStartAndACb3IsNotAskedFor500Hz) {
  FakeRtdeStream stream;
  Script s;
  stream.responder = [&](const FakeRtdeStream::Package& p) { return answer(s, p); };
  petmoco::ur::RtdeClientConfig cfg;
  cfg.frequency_hz = 500.0;
  {
    RtdeClient client(stream, cfg);
    ASSERT_NO_THROW(client.configure());
    ASSERT_EQ(s.requests.size(), 4u);  // V, v, O, I: nothing started
    EXPECT_FALSE(client.waitForState(std::chrono::microseconds(0)));
    ASSERT_NO_THROW(client.start());
    ASSERT_EQ(s.requests.size(), 5u);
    EXPECT_EQ(s.requests[4], ref::start());
  }
  // URControl 3.14 (CB3) runs at 125 Hz: 500 Hz is refused before the output setup, 125 Hz is not.
  FakeRtdeStream cb3;
  Script s3;
  s3.major = 3;
  s3.minor = 14;
  cb3.responder = [&](const FakeRtdeStream::Package& p) { return answer(s3, p); };
  RtdeClient fast(cb3, cfg);
  try {
    fast.configure();
    FAIL() << "no error";
  } catch (const petmoco::ProtocolError& e) {
    EXPECT_NE(std::string(e.what()).find("(URControl 3.14) runs at 125 Hz, below the output "
                                         "frequency asked for (500 Hz"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(s3.requests.size(), 2u);  // V, v: no output setup
  FakeRtdeStream cb3b;
  Script s4;
  s4.major = 3;
  cb3b.responder = [&](const FakeRtdeStream::Package& p) { return answer(s4, p); };
  cfg.frequency_hz = 125.0;
  RtdeClient slow(cb3b, cfg);
  EXPECT_NO_THROW(slow.setup());
  EXPECT_THROW(RtdeClient(cb3b, cfg).start(), petmoco::ProtocolError);  // not configured
}

TEST(RtdeClient, DecodesDataPackagesIntoRobotState) {
  FakeRtdeStream stream;
  Script s;
  stream.responder = [&](const FakeRtdeStream::Package& p) { return answer(s, p); };
  RtdeClient client(stream);
  client.setup();
  EXPECT_FALSE(client.waitForState(std::chrono::microseconds(0)));
  stream.push(dataPackage(12.5, 1.0, 7, 2, 41));
  stream.setChunk(7);  // the package arrives in pieces
  ASSERT_TRUE(client.waitForState(std::chrono::microseconds(0)) ||
              client.waitForState(std::chrono::microseconds(0)));
  while (client.waitForState(std::chrono::microseconds(0))) {
  }
  const auto& st = client.latest();
  EXPECT_EQ(st.time_s, 12.5);
  EXPECT_DOUBLE_EQ(st.q_target[1], 1.1);
  EXPECT_DOUBLE_EQ(st.qd_target[0], 2.0);
  EXPECT_DOUBLE_EQ(st.q_actual[5], 3.5);
  EXPECT_DOUBLE_EQ(st.qd_actual[2], 4.2);
  EXPECT_DOUBLE_EQ(st.tcp_pose[0], 5.0);
  EXPECT_DOUBLE_EQ(st.tcp_speed[3], 6.3);
  EXPECT_DOUBLE_EQ(st.tcp_pose_target[4], 7.4);
  EXPECT_DOUBLE_EQ(st.tcp_speed_target[5], 8.5);
  EXPECT_EQ(st.digital_input_bits, 0x8000000000000005ull);
  EXPECT_EQ(st.motor_temperatures[2], 32.0);
  EXPECT_EQ(st.robot_mode, 7);
  EXPECT_EQ(st.joint_modes[4], 253);
  EXPECT_EQ(st.safety_mode, 1);
  EXPECT_EQ(st.speed_scaling, 0.75);
  EXPECT_EQ(st.runtime_state, 2);
  EXPECT_TRUE(st.has_runtime_state && st.has_safety_mode && st.has_tcp_target);
  EXPECT_EQ(client.acknowledged(), 41);
  EXPECT_EQ(client.stats().packets, 1u);
}

TEST(RtdeClient, CountsMissedCyclesFromTheTimestamp) {
  FakeRtdeStream stream;
  Script s;
  stream.responder = [&](const FakeRtdeStream::Package& p) { return answer(s, p); };
  petmoco::ur::RtdeClientConfig cfg;
  cfg.frequency_hz = 500.0;
  RtdeClient client(stream, cfg);
  client.setup();
  for (double t : {1.000, 1.002, 1.004, 1.010, 1.012, 1.012}) {
    stream.push(dataPackage(t, 0, 7, 2, 0));
    client.waitForState(std::chrono::microseconds(0));
  }
  EXPECT_EQ(client.stats().packets, 6u);
  EXPECT_EQ(client.stats().missed_cycles, 2u);  // 1.004 -> 1.010 skips two 2 ms cycles
  EXPECT_EQ(client.stats().time_regressions, 1u);
}

TEST(RtdeClient, SendWritesTheCommandRegistersWithAnIncrementingSequence) {
  FakeRtdeStream stream;
  Script s;
  stream.responder = [&](const FakeRtdeStream::Package& p) { return answer(s, p); };
  RtdeClient client(stream);
  client.setup();
  stream.fromClient().clear();
  petmoco::ur::SpeedL sl;
  sl.twist = {0.01, -0.02, 0.03, 0.1, -0.2, 0.3};
  sl.acceleration = 5.0;
  sl.time_s = 0.032;
  ASSERT_TRUE(client.send(sl));
  ASSERT_TRUE(client.send(petmoco::ur::StopL{2.0}));
  ref::Package a(ref::kU);
  a.u8(5).i32(1).i32(1);
  for (double v : sl.twist) a.f64(v);
  a.f64(5.0).f64(0.032).f64(5.0);
  ref::Package b(ref::kU);
  b.u8(5).i32(2).i32(2);
  for (int i = 0; i < 6; ++i) b.f64(0.0);
  b.f64(2.0).f64(0.0).f64(0.0);
  Bytes want = a.finish();
  const Bytes second = b.finish();
  want.insert(want.end(), second.begin(), second.end());
  EXPECT_EQ(stream.fromClient(), want);
  EXPECT_EQ(client.nextSequence(), 3);

  // A non-finite command becomes a stop, never a NaN in a register.
  sl.twist[0] = std::nan("");
  stream.fromClient().clear();
  ASSERT_TRUE(client.send(sl));
  EXPECT_EQ(client.lastRegisters().command, petmoco::ur::rtde::ControlCommand::kStopL);
  EXPECT_EQ(client.stats().commands_replaced_by_stop, 1u);
  for (double v : client.lastRegisters().twist) EXPECT_EQ(v, 0.0);
}

TEST(RtdeClient, RefusalsAreProtocolErrorsThatNameTheVariable) {
  {
    FakeRtdeStream stream;
    Script s;
    s.accept_version = false;
    stream.responder = [&](const FakeRtdeStream::Package& p) { return answer(s, p); };
    RtdeClient client(stream);
    try {
      client.setup();
      FAIL() << "no exception";
    } catch (const petmoco::ProtocolError& e) {
      EXPECT_NE(std::string(e.what()).find("protocol version 2"), std::string::npos) << e.what();
    }
  }
  struct Case {
    std::string outputs, inputs, expect;
  };
  std::string not_found = kOutputTypes;
  not_found.replace(not_found.find("VECTOR6D,VECTOR6D,VECTOR6D,VECTOR6D,VECTOR6D,VECTOR6D,"
                                   "VECTOR6D,VECTOR6D"),
                    8, "NOT_FOUND");  // target_q
  std::string wrong = kOutputTypes;
  wrong.replace(wrong.find("UINT32"), 6, "DOUBLE");  // runtime_state
  std::string in_use = kInputTypes;
  in_use.replace(in_use.find("INT32,INT32"), 11, "INT32,IN_USE");
  const Case cases[] = {
      {not_found, kInputTypes, "'target_q' is NOT_FOUND"},
      {wrong, kInputTypes, "'runtime_state' has type DOUBLE, expected UINT32"},
      {kOutputTypes, in_use, "'input_int_register_25' is IN_USE"},
      {"DOUBLE,VECTOR6D", kInputTypes, "'target_qd' has type (missing)"},
      {kOutputTypes, "INT32,INT32,DOUBLE", "'input_double_register_25' has type (missing)"},
  };
  for (const Case& c : cases) {
    FakeRtdeStream stream;
    Script s;
    s.output_types = c.outputs;
    s.input_types = c.inputs;
    stream.responder = [&](const FakeRtdeStream::Package& p) { return answer(s, p); };
    RtdeClient client(stream);
    try {
      client.setup();
      ADD_FAILURE() << "no exception for " << c.expect;
    } catch (const petmoco::ProtocolError& e) {
      EXPECT_NE(std::string(e.what()).find(c.expect), std::string::npos) << e.what();
    }
  }
}

TEST(RtdeClient, NoReplyIsATimeoutAndAClosedStreamANetworkError) {
  {
    FakeRtdeStream stream;
    Script s;
    s.answer_start = false;
    stream.responder = [&](const FakeRtdeStream::Package& p) { return answer(s, p); };
    petmoco::ur::RtdeClientConfig cfg;
    cfg.reply_timeout = std::chrono::milliseconds(30);
    RtdeClient client(stream, cfg);
    EXPECT_THROW(client.setup(), petmoco::TimeoutError);
  }
  {
    FakeRtdeStream stream;
    stream.responder = [&](const FakeRtdeStream::Package&) {
      stream.close();
      return Bytes{};
    };
    RtdeClient client(stream);
    EXPECT_THROW(client.setup(), petmoco::NetworkError);
  }
}

TEST(RtdeClient, AGarbledStreamStopsTheClient) {
  FakeRtdeStream stream;
  Script s;
  stream.responder = [&](const FakeRtdeStream::Package& p) { return answer(s, p); };
  RtdeClient client(stream);
  client.setup();
  stream.push(dataPackage(1.0, 0, 7, 2, 0));
  stream.push(Bytes{0x00, 0x01, 0x55});  // size 1: no RTDE package is that small
  EXPECT_TRUE(client.waitForState(std::chrono::microseconds(0)));
  EXPECT_FALSE(client.waitForState(std::chrono::microseconds(0)));
  EXPECT_EQ(client.stats().disconnects, 1u);
  EXPECT_FALSE(client.send(petmoco::ur::StopL{}));
  // A data package with another recipe id is counted, not decoded.
  FakeRtdeStream s2;
  Script sc;
  s2.responder = [&](const FakeRtdeStream::Package& p) { return answer(sc, p); };
  RtdeClient c2(s2);
  c2.setup();
  Bytes other = dataPackage(1.0, 0, 7, 2, 0);
  other[3] = 9;
  s2.push(other);
  EXPECT_FALSE(c2.waitForState(std::chrono::microseconds(0)));
  EXPECT_EQ(c2.rtdeStats().bad_data_packages, 1u);
}

}  // namespace
