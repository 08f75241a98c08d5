// SPDX-License-Identifier: MIT
// RTDE in the simulator: the session's protocol (recipes, frequency, refusals, IN_USE, pause,
// broken framing), the control program through the real client in lock-step at 500 Hz and 125 Hz
// (motion, command-to-target latency, speedl t expiry, the watchdog, invalid registers, a new
// program replacing it), and the TCP server with the socket client.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "petmoco/error.hpp"
#include "petmoco/ur/rtde_client.hpp"
#include "petmoco/ur/tcp_stream.hpp"
#include "petmoco/ursim/controller.hpp"
#include "petmoco/ursim/rtde_in_process.hpp"
#include "petmoco/ursim/rtde_server.hpp"

namespace {

namespace rtde = petmoco::ur::rtde;
using petmoco::ur::RtdeClient;
using petmoco::ur::SpeedL;
using petmoco::ursim::ControllerConfig;
using petmoco::ursim::InProcessRtdeStream;
using petmoco::ursim::UrController;
using Bytes = std::vector<std::uint8_t>;

ControllerConfig eSeries() {
  ControllerConfig c;
  c.robot = petmoco::ursim::RobotModel::kUr5;
  c.version = petmoco::ur::RtVersion::kV5_10;
  c.period_s = 0.002;
  return c;
}

// Sends request bytes to the session and returns every package it queued.
std::vector<Bytes> talk(petmoco::ursim::RtdeSession& s, const Bytes& request) {
  s.receive(request.data(), request.size(), std::nan(""));
  std::vector<Bytes> out;
  rtde::Framer f;
  f.push(s.output().data(), s.output().size());
  s.output().clear();
  rtde::PackageView p;
  while (f.next(p)) {
    Bytes b = {static_cast<std::uint8_t>((p.size + 3) >> 8),
               static_cast<std::uint8_t>((p.size + 3) & 0xFF), p.type};
    b.insert(b.end(), p.payload, p.payload + p.size);
    out.push_back(b);
  }
  return out;
}

Bytes pkg(std::size_t n, const std::uint8_t* buf) { return Bytes(buf, buf + n); }

TEST(RtdeSession, NegotiatesRecipesAndSendsAtTheOutputFrequency) {
  UrController c(eSeries());
  petmoco::ursim::RtdeSession s(c, nullptr);
  std::uint8_t buf[4096];
  // Setup before negotiation is refused with a message.
  auto r = talk(s, pkg(rtde::encodeSetupOutputs(buf, sizeof buf, 125, "timestamp"), buf));
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0][2], 'M');
  EXPECT_EQ(r[1][3], 0);  // recipe id 0: refused
  r = talk(s, pkg(rtde::encodeRequestProtocolVersion(buf, sizeof buf, 1), buf));
  EXPECT_EQ(r.at(0), (Bytes{0, 4, 'V', 0}));  // protocol 1 is not spoken
  r = talk(s, pkg(rtde::encodeRequestProtocolVersion(buf, sizeof buf, 2), buf));
  EXPECT_EQ(r.at(0), (Bytes{0, 4, 'V', 1}));
  r = talk(s, pkg(rtde::encodeGetUrControlVersion(buf, sizeof buf), buf));
  ASSERT_EQ(r.at(0).size(), 19u);
  EXPECT_EQ(r[0][6], 5);    // major 5 (e-Series)
  EXPECT_EQ(r[0][10], 10);  // minor 10
  // Above the control rate, and an unknown variable.
  r = talk(s, pkg(rtde::encodeSetupOutputs(buf, sizeof buf, 1000, "timestamp"), buf));
  EXPECT_EQ(r.back()[3], 0);
  r = talk(s, pkg(rtde::encodeSetupOutputs(buf, sizeof buf, 125, "timestamp,no_such"), buf));
  EXPECT_EQ(std::string(r.back().begin() + 4, r.back().end()), "DOUBLE,NOT_FOUND");
  // Start without an output recipe is refused.
  r = talk(s, pkg(rtde::encodeStart(buf, sizeof buf), buf));
  EXPECT_EQ(r.back(), (Bytes{0, 4, 'S', 0}));
  r = talk(s, pkg(rtde::encodeSetupOutputs(buf, sizeof buf, 125,
                                           "timestamp,actual_q,output_int_register_24"),
                  buf));
  EXPECT_EQ(r.back()[3], 1);
  EXPECT_EQ(std::string(r.back().begin() + 4, r.back().end()), "DOUBLE,VECTOR6D,INT32");
  r = talk(s, pkg(rtde::encodeStart(buf, sizeof buf), buf));
  EXPECT_EQ(r.back(), (Bytes{0, 4, 'S', 1}));
  // 125 Hz on a 500 Hz controller: one package every fourth cycle, with that cycle's time.
  rtde::Recipe recipe;
  recipe.id = 1;
  rtde::parseTypeList("DOUBLE,VECTOR6D,INT32", recipe, nullptr);
  std::vector<double> times;
  for (int k = 0; k < 40; ++k) {
    c.step();
    s.onCycle();
    rtde::Framer f;
    f.push(s.output().data(), s.output().size());
    s.output().clear();
    rtde::PackageView p;
    while (f.next(p)) {
      rtde::DataReader rd;
      ASSERT_TRUE(rd.bind(recipe, p));
      times.push_back(rd.getDouble(0));
      EXPECT_EQ(rd.getInt(2), 0);
    }
  }
  ASSERT_EQ(times.size(), 10u);
  for (std::size_t i = 1; i < times.size(); ++i) EXPECT_NEAR(times[i] - times[i - 1], 0.008, 1e-9);
  // Setup while synchronising is refused; pause stops the packages.
  r = talk(s, pkg(rtde::encodeSetupInputs(buf, sizeof buf, "input_int_register_24"), buf));
  EXPECT_EQ(r.back()[3], 0);
  r = talk(s, pkg(rtde::encodePause(buf, sizeof buf), buf));
  EXPECT_EQ(r.back(), (Bytes{0, 4, 'P', 1}));
  for (int k = 0; k < 8; ++k) {
    c.step();
    s.onCycle();
  }
  EXPECT_TRUE(s.output().empty());
  // A bad header breaks the session (the server then closes the connection).
  const Bytes junk = {0x00, 0x01, 'U'};
  s.receive(junk.data(), junk.size(), std::nan(""));
  EXPECT_TRUE(s.broken());
}

TEST(RtdeSession, TwoClientsCannotWriteTheSameInputs) {
  UrController c(eSeries());
  petmoco::ursim::RtdeInputOwnership owners;
  petmoco::ursim::RtdeSession a(c, &owners);
  petmoco::ursim::RtdeSession b(c, &owners);
  std::uint8_t buf[4096];
  for (auto* s : {&a, &b}) talk(*s, pkg(rtde::encodeRequestProtocolVersion(buf, 4096, 2), buf));
  auto r = talk(a, pkg(rtde::encodeSetupInputs(buf, sizeof buf,
                                               "input_int_register_24,input_double_register_1"),
                       buf));
  EXPECT_EQ(r.back()[3], 1);
  r = talk(b, pkg(rtde::encodeSetupInputs(buf, sizeof buf,
                                          "input_double_register_2,input_int_register_24"),
                  buf));
  EXPECT_EQ(r.back()[3], 0);
  EXPECT_EQ(std::string(r.back().begin() + 4, r.back().end()), "DOUBLE,IN_USE");
  // b's refused setup released input_double_register_2 again; a disconnecting frees the rest.
  EXPECT_TRUE(owners.claim("input_double_register_2", &c));
  owners.release("input_double_register_2", &c);
  {
    petmoco::ursim::RtdeSession gone(c, &owners);
    talk(gone, pkg(rtde::encodeRequestProtocolVersion(buf, 4096, 2), buf));
    r = talk(gone, pkg(rtde::encodeSetupInputs(buf, sizeof buf, "input_int_register_30"), buf));
    EXPECT_EQ(r.back()[3], 1);
  }
  r = talk(b, pkg(rtde::encodeSetupInputs(buf, sizeof buf, "input_int_register_30"), buf));
  EXPECT_EQ(r.back()[3], 1);
}

// The client, the control program and the controller in lock-step.
struct LockStep {
  explicit LockStep(ControllerConfig cfg, double watchdog_hz = 25.0)
      : controller(cfg), stream(controller), client(stream, clientConfig(cfg)) {
    client.setup();
    petmoco::ursim::submitProgram(
        controller, rtde::formatControlScript(watchdog_hz, controller.config().period_s));
  }
  static petmoco::ur::RtdeClientConfig clientConfig(const ControllerConfig& c) {
    petmoco::ur::RtdeClientConfig r;
    r.frequency_hz = 1.0 / c.period_s;
    return r;
  }
  // One cycle: the controller steps, the client reads the new state and answers.
  bool cycle(const petmoco::ur::Command* command) {
    controller.step();
    const bool got = client.waitForState(std::chrono::microseconds(0));
    if (command != nullptr) client.send(*command);
    return got;
  }
  UrController controller;
  InProcessRtdeStream stream;
  RtdeClient client;
};

TEST(RtdeControl, SpeedlThroughRegistersMovesTheRobotAt500Hz) {
  LockStep ls(eSeries());
  SpeedL s;
  s.twist = {0.05, 0.0, 0.0, 0.0, 0.0, 0.0};
  s.acceleration = 5.0;
  s.time_s = 0.008;
  const petmoco::ur::Command cmd = s;
  const double x0 = ls.controller.state().tcp_pose[0];
  int got = 0;
  for (int k = 0; k < 250; ++k) got += ls.cycle(&cmd);  // 0.5 s
  EXPECT_EQ(got, 250);
  EXPECT_EQ(ls.controller.controlProgram().running, true);
  EXPECT_EQ(ls.client.latest().runtime_state, rtde::runtime_state::kPlaying);
  EXPECT_NEAR(ls.client.latest().tcp_speed[0], 0.05, 1e-6);
  EXPECT_NEAR(ls.client.latest().tcp_pose_target[1], ls.controller.state().tcp_pose_target[1],
              1e-12);
  // 0.5 s at 0.05 m/s less the start-up (program start, ramp, two-cycle latency, servo lag).
  const double dx = ls.client.latest().tcp_pose[0] - x0;
  EXPECT_GT(dx, 0.05 * 0.5 - 0.05 * 0.020);
  EXPECT_LT(dx, 0.05 * 0.5);
  // The acknowledge register trails the sequence by the pipeline (two cycles).
  EXPECT_GE(ls.client.acknowledged(), ls.client.nextSequence() - 4);
  EXPECT_EQ(ls.controller.scriptsRejected(), 0u);
}

// Command-to-target latency: a command sent right after state k shows first in state k+2, i.e.
// 4 ms at 500 Hz against 16 ms over the 125 Hz real-time interface (docs/ur.md).
TEST(RtdeControl, CommandToTargetLatencyIsTwoCycles) {
  for (const double period : {0.002, 0.008}) {
    ControllerConfig cfg = eSeries();
    cfg.period_s = period;
    if (period > 0.005) cfg.version = petmoco::ur::RtVersion::kV3_14;
    LockStep ls(cfg);
    const petmoco::ur::Command none = petmoco::ur::StopL{2.0};
    for (int k = 0; k < 10; ++k) ls.cycle(&none);
    SpeedL s;
    s.twist = {0.02, 0, 0, 0, 0, 0};
    s.acceleration = 100.0;
    s.time_s = 0.1;
    const petmoco::ur::Command go = s;
    ls.cycle(&go);  // sent right after state k
    const double t_sent = ls.client.latest().time_s;
    double t_moved = -1;
    for (int k = 0; k < 10 && t_moved < 0; ++k) {
      ls.cycle(&go);
      if (std::fabs(ls.client.latest().tcp_speed_target[0]) > 1e-9)
        t_moved = ls.client.latest().time_s;
    }
    EXPECT_NEAR(t_moved - t_sent, 2 * period, 1e-9) << "period " << period;
  }
}

TEST(RtdeControl, ACommandOlderThanItsTimeStopsTheRobot) {
  LockStep ls(eSeries(), 5.0);  // a slow watchdog, so only the t rule acts
  SpeedL s;
  s.twist = {0.05, 0, 0, 0, 0, 0};
  s.acceleration = 2.0;
  s.time_s = 0.020;
  const petmoco::ur::Command cmd = s;
  for (int k = 0; k < 100; ++k) ls.cycle(&cmd);
  ASSERT_NEAR(ls.controller.state().tcp_speed[0], 0.05, 1e-6);
  // Re-send the same sequence (the watchdog register is written, the command does not change):
  // after t the program replaces the speedl by stopl(a) and the robot stops at a = 2 m/s^2.
  std::uint8_t buf[256];
  rtde::Recipe in;
  in.id = 1;
  rtde::parseTypeList("INT32,INT32,DOUBLE,DOUBLE,DOUBLE,DOUBLE,DOUBLE,DOUBLE,DOUBLE,DOUBLE,DOUBLE",
                      in, nullptr);
  const rtde::ControlRegisters& regs = ls.client.lastRegisters();
  rtde::DataWriter w(buf, sizeof buf, in);
  w.setInt(0, 1);
  w.setInt(1, regs.sequence);
  for (std::size_t i = 0; i < 6; ++i) w.setDouble(2 + i, regs.twist[i]);
  w.setDouble(8, 2.0);
  w.setDouble(9, 0.020);
  w.setDouble(10, 2.0);
  const std::size_t n = w.finish();
  double stopped_at = -1;
  const double t0 = ls.controller.time();
  for (int k = 0; k < 100; ++k) {
    ls.controller.step();
    ls.stream.write(buf, n);
    if (stopped_at < 0 && std::fabs(ls.controller.state().tcp_speed_target[0]) < 1e-12) {
      stopped_at = ls.controller.time() - t0;
    }
  }
  // t = 20 ms, then 0.05 / 2 = 25 ms of deceleration (plus the cycle it is seen in).
  EXPECT_GT(stopped_at, 0.020 + 0.025 - 0.003);
  EXPECT_LT(stopped_at, 0.020 + 0.025 + 0.008);
  EXPECT_TRUE(ls.controller.controlProgram().running);  // the program itself keeps running
}

TEST(RtdeControl, TheWatchdogStopsTheProgramWhenTheHostGoesQuiet) {
  LockStep ls(eSeries(), 25.0);  // 40 ms
  SpeedL s;
  s.twist = {0.05, 0, 0, 0, 0, 0};
  s.acceleration = 5.0;
  s.time_s = 1.0;  // long t: only the watchdog can stop it
  const petmoco::ur::Command cmd = s;
  for (int k = 0; k < 100; ++k) ls.cycle(&cmd);
  ASSERT_TRUE(ls.controller.controlProgram().running);
  double stopped_at = -1;
  const double t0 = ls.controller.time();
  for (int k = 0; k < 100; ++k) {
    ls.cycle(nullptr);
    if (stopped_at < 0 && !ls.controller.controlProgram().running) {
      stopped_at = ls.controller.time() - t0;
    }
  }
  EXPECT_NEAR(stopped_at, 0.040, 0.005);
  EXPECT_EQ(ls.client.latest().runtime_state, rtde::runtime_state::kStopped);
  EXPECT_NEAR(ls.controller.state().tcp_speed[0], 0.0, 1e-9);
  bool logged = false;
  for (const auto& line : ls.controller.log())
    logged |= line.find("RTDE watchdog") != std::string::npos;
  EXPECT_TRUE(logged);
  // Commands no longer move it: the program must be uploaded again.
  for (int k = 0; k < 50; ++k) ls.cycle(&cmd);
  EXPECT_NEAR(ls.controller.state().tcp_speed[0], 0.0, 1e-9);
  petmoco::ursim::submitProgram(ls.controller, rtde::formatControlScript(25.0, 0.002));
  for (int k = 0; k < 100; ++k) ls.cycle(&cmd);
  EXPECT_NEAR(ls.controller.state().tcp_speed[0], 0.05, 1e-6);
}

TEST(RtdeControl, InvalidRegistersAndNewProgramsStopTheControlProgram) {
  {
    LockStep ls(eSeries());
    // A raw input package with a NaN twist (the client would never send one).
    std::uint8_t buf[256];
    rtde::Recipe in;
    in.id = 1;
    rtde::parseTypeList(
        "INT32,INT32,DOUBLE,DOUBLE,DOUBLE,DOUBLE,DOUBLE,DOUBLE,DOUBLE,DOUBLE,DOUBLE", in, nullptr);
    rtde::DataWriter w(buf, sizeof buf, in);
    w.setInt(0, 1);
    w.setInt(1, 7);
    w.setDouble(2, std::nan(""));
    w.setDouble(8, 1.0);
    w.setDouble(9, 1.0);
    w.setDouble(10, 1.0);
    ls.controller.step();
    ls.stream.write(buf, w.finish());
    for (int k = 0; k < 5; ++k) ls.controller.step();
    EXPECT_FALSE(ls.controller.controlProgram().running);
  }
  {
    LockStep ls(eSeries());
    const petmoco::ur::Command stop = petmoco::ur::StopL{2.0};
    for (int k = 0; k < 10; ++k) ls.cycle(&stop);
    ASSERT_TRUE(ls.controller.controlProgram().running);
    ls.controller.submitScript("speedl([0.01,0,0,0,0,0],1.0,0.1)");
    for (int k = 0; k < 3; ++k) ls.cycle(&stop);
    EXPECT_FALSE(ls.controller.controlProgram().running);  // replaced by the one-liner
    ls.controller.injectProtectiveStop();
    petmoco::ursim::submitProgram(ls.controller, rtde::formatControlScript(25.0, 0.002));
    for (int k = 0; k < 3; ++k) ls.cycle(&stop);
    EXPECT_FALSE(ls.controller.controlProgram().running);  // refused while protective stopped
    // Other def programs are rejected, never run.
    const auto rejected = ls.controller.scriptsRejected();
    petmoco::ursim::submitProgram(ls.controller,
                                  "def other():\n  speedl([0.1,0,0,0,0,0],1,1)\nend\n");
    for (int k = 0; k < 3; ++k) ls.cycle(&stop);
    EXPECT_EQ(ls.controller.scriptsRejected(), rejected + 1);
  }
}

// Over TCP: UrSimServer + RtdeServer on loopback, the socket client at the controller's pace.
TEST(RtdeServer, TheSocketClientDrivesTheRobotAt500Hz) {
  petmoco::ursim::ServerConfig cfg;
  cfg.rt_port = 0;
  cfg.dashboard_port = 0;
  cfg.controller = eSeries();
  petmoco::ursim::UrSimServer server(cfg);
  petmoco::ursim::RtdeServerConfig rcfg;
  rcfg.port = 0;
  petmoco::ursim::RtdeServer rtde_server(rcfg);
  rtde_server.listen();
  server.addService(&rtde_server);
  server.start();

  // Set up RTDE and write the registers first, then start the program (its watchdog counts from
  // the program's start).
  petmoco::ur::TcpStream tcp;
  tcp.connect("127.0.0.1", rtde_server.port(), std::chrono::milliseconds(2000));
  petmoco::ur::RtdeClientConfig ccfg;
  ccfg.frequency_hz = 500.0;
  RtdeClient client(tcp, ccfg);
  client.setup();
  ASSERT_TRUE(client.send(petmoco::ur::StopL{2.0}));
  petmoco::ur::sendProgram("127.0.0.1", server.rtPort(), rtde::formatControlScript(5.0, 0.002),
                           std::chrono::milliseconds(2000));
  SpeedL s;
  s.twist = {0.0, 0.03, 0.0, 0.0, 0.0, 0.0};
  s.acceleration = 5.0;
  s.time_s = 0.1;
  int states = 0;
  const auto start = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - start < std::chrono::milliseconds(600)) {
    if (client.waitForState(std::chrono::milliseconds(50))) {
      ++states;
      client.send(s);
    }
  }
  // 600 ms at 500 Hz; the shared machine may delay some cycles, so allow a margin.
  EXPECT_GT(states, 150);
  EXPECT_EQ(client.latest().runtime_state, rtde::runtime_state::kPlaying);
  EXPECT_NEAR(client.latest().tcp_speed[1], 0.03, 1e-6);
  EXPECT_GT(client.acknowledged(), 0);
  // The host goes quiet: the 5 Hz watchdog stops the program within 200 ms (+ scheduling).
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  bool running = true;
  server.withController([&](UrController& c) { running = c.controlProgram().running; });
  EXPECT_FALSE(running);
  server.stop();
  EXPECT_GT(rtde_server.dataPackagesSent(), 150u);
}

}  // namespace
