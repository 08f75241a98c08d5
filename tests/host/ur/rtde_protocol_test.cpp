// SPDX-License-Identifier: MIT
// The RTDE codec against packages built from the RTDE guide's tables by an independent writer
// (rtde_reference_packages.hpp), plus two byte vectors published in the UR Client Library's tests.
#include "petmoco/ur/rtde_protocol.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "petmoco/ur/rtde_program.hpp"
#include "petmoco/ur/rtde_variables.hpp"
#include "rtde_reference_packages.hpp"

namespace {

namespace rtde = petmoco::ur::rtde;
namespace ref = petmoco::test::rtde_ref;
using Bytes = std::vector<std::uint8_t>;

Bytes encoded(std::size_t n, const std::uint8_t* buf) { return Bytes(buf, buf + n); }

rtde::PackageView view(const Bytes& b) {
  rtde::PackageView p;
  p.type = b.at(2);
  p.payload = b.data() + 3;
  p.size = b.size() - 3;
  return p;
}

TEST(RtdeCodec, RequestsMatchTheGuidesLayouts) {
  std::uint8_t buf[4096];
  EXPECT_EQ(encoded(rtde::encodeRequestProtocolVersion(buf, sizeof buf, 2), buf),
            ref::requestProtocolVersion(2));
  EXPECT_EQ(ref::requestProtocolVersion(2), (Bytes{0x00, 0x05, 0x56, 0x00, 0x02}));
  EXPECT_EQ(encoded(rtde::encodeGetUrControlVersion(buf, sizeof buf), buf),
            (Bytes{0x00, 0x03, 0x76}));
  EXPECT_EQ(encoded(rtde::encodeSetupOutputs(buf, sizeof buf, 500.0, "timestamp,actual_q"), buf),
            ref::setupOutputs(500.0, "timestamp,actual_q"));
  EXPECT_EQ(encoded(rtde::encodeSetupInputs(buf, sizeof buf, "input_int_register_24"), buf),
            ref::setupInputs("input_int_register_24"));
  EXPECT_EQ(encoded(rtde::encodeStart(buf, sizeof buf), buf), (Bytes{0x00, 0x03, 0x53}));
  EXPECT_EQ(encoded(rtde::encodePause(buf, sizeof buf), buf), (Bytes{0x00, 0x03, 0x50}));
  EXPECT_EQ(encoded(rtde::encodeTextMessage(buf, sizeof buf, "hello", "petmoco",
                                            rtde::MessageLevel::kWarning),
                    buf),
            ref::textMessage("hello", "petmoco", 2));
}

TEST(RtdeCodec, RepliesMatchTheGuidesLayouts) {
  std::uint8_t buf[4096];
  EXPECT_EQ(encoded(rtde::encodeAcceptReply(buf, sizeof buf,
                                            rtde::PackageType::kRequestProtocolVersion, true),
                    buf),
            ref::acceptReply(ref::kV, true));
  EXPECT_EQ(
      encoded(rtde::encodeAcceptReply(buf, sizeof buf, rtde::PackageType::kStart, false), buf),
      (Bytes{0x00, 0x04, 0x53, 0x00}));
  EXPECT_EQ(encoded(rtde::encodeUrControlVersion(buf, sizeof buf, {5, 10, 3, 1234}), buf),
            ref::urControlVersion(5, 10, 3, 1234));
  EXPECT_EQ(encoded(rtde::encodeSetupReply(buf, sizeof buf, rtde::PackageType::kSetupOutputs, 1,
                                           "DOUBLE,VECTOR6D"),
                    buf),
            ref::setupReply(ref::kO, 1, "DOUBLE,VECTOR6D"));
}

TEST(RtdeCodec, DecodesTheReferencePackages) {
  bool ok = false;
  EXPECT_TRUE(rtde::decodeAcceptReply(view(ref::acceptReply(ref::kV, true)), ok));
  EXPECT_TRUE(ok);
  EXPECT_TRUE(rtde::decodeAcceptReply(view(ref::acceptReply(ref::kS, false)), ok));
  EXPECT_FALSE(ok);
  std::uint16_t v = 0;
  EXPECT_TRUE(rtde::decodeUint16Payload(view(ref::requestProtocolVersion(2)), v));
  EXPECT_EQ(v, 2);
  rtde::ControllerVersion cv;
  ASSERT_TRUE(rtde::decodeUrControlVersion(view(ref::urControlVersion(3, 15, 7, 106331)), cv));
  EXPECT_EQ(cv.major, 3u);
  EXPECT_EQ(cv.minor, 15u);
  EXPECT_EQ(cv.bugfix, 7u);
  EXPECT_EQ(cv.build, 106331u);
  double hz = 0;
  std::string_view names;
  const Bytes setup = ref::setupOutputs(125.0, "a,b");  // the views point into it
  ASSERT_TRUE(rtde::decodeSetupOutputsRequest(view(setup), hz, names));
  EXPECT_EQ(hz, 125.0);
  EXPECT_EQ(names, "a,b");
  std::uint8_t id = 0;
  std::string_view types;
  const Bytes reply = ref::setupReply(ref::kI, 7, "INT32,DOUBLE");
  ASSERT_TRUE(rtde::decodeSetupReply(view(reply), id, types));
  EXPECT_EQ(id, 7);
  EXPECT_EQ(types, "INT32,DOUBLE");
  std::string_view msg, src;
  rtde::MessageLevel level{};
  const Bytes text = ref::textMessage("watchdog", "ctrl", 1);
  ASSERT_TRUE(rtde::decodeTextMessage(view(text), msg, src, level));
  EXPECT_EQ(msg, "watchdog");
  EXPECT_EQ(src, "ctrl");
  EXPECT_EQ(level, rtde::MessageLevel::kError);
}

TEST(RtdeCodec, MalformedPayloadsAreRejected) {
  bool ok = false;
  EXPECT_FALSE(rtde::decodeAcceptReply(view(Bytes{0, 5, 'V', 1, 1}), ok));  // two bytes
  EXPECT_FALSE(rtde::decodeAcceptReply(view(Bytes{0, 4, 'V', 2}), ok));     // not 0/1
  rtde::ControllerVersion cv;
  EXPECT_FALSE(rtde::decodeUrControlVersion(view(Bytes{0, 7, 'v', 0, 0, 0, 5}), cv));
  std::string_view msg, src;
  rtde::MessageLevel level{};
  // Message length beyond the payload, a source length that does not end at the level, a level > 3.
  EXPECT_FALSE(rtde::decodeTextMessage(view(Bytes{0, 7, 'M', 9, 'a', 0, 1}), msg, src, level));
  EXPECT_FALSE(rtde::decodeTextMessage(view(Bytes{0, 8, 'M', 1, 'a', 2, 'b', 1}), msg, src, level));
  EXPECT_FALSE(rtde::decodeTextMessage(view(ref::textMessage("x", "y", 4)), msg, src, level));
  double hz = 0;
  std::string_view names;
  EXPECT_FALSE(rtde::decodeSetupOutputsRequest(view(Bytes{0, 6, 'O', 1, 2, 3}), hz, names));
  std::uint8_t buf[16];
  EXPECT_EQ(rtde::encodeSetupOutputs(buf, sizeof buf, 500.0, "timestamp,actual_q"), 0u);
  EXPECT_EQ(rtde::encodeSetupInputs(buf, sizeof buf, std::string(3000, 'a')), 0u);
}

// Every type: the DataWriter's bytes equal the reference writer's, and the reader gets the values.
TEST(RtdeCodec, DataPackagesOfEveryTypeMatchTheReference) {
  rtde::Recipe recipe;
  recipe.id = 3;
  const char* names[] = {"BOOL",   "UINT8",    "UINT32",   "UINT64",       "INT32",
                         "DOUBLE", "VECTOR3D", "VECTOR6D", "VECTOR6INT32", "VECTOR6UINT32"};
  std::string list;
  for (const char* n : names) list += std::string(list.empty() ? "" : ",") + n;
  ASSERT_EQ(rtde::parseTypeList(list, recipe, nullptr), rtde::RecipeStatus::kOk);
  ASSERT_EQ(recipe.count, 10u);
  EXPECT_EQ(recipe.data_size, 1u + 1 + 4 + 8 + 4 + 8 + 24 + 48 + 24 + 24);

  const double v3[3] = {1.5, -2.5, 3.5};
  const double v6[6] = {-1.6007, -1.7271, -2.203, -0.808, 1.5951, -0.031};
  const std::int64_t i6[6] = {-1, 2, -3, 4, -5, 6};
  const std::int64_t u6[6] = {1, 2, 3, 4, 5, 0xFFFFFFFF};
  ref::Package expect(ref::kU);
  expect.u8(3).u8(1).u8(0xA5).u32(0x12345678).u64(0x0123456789ABCDEFull).i32(-123456789);
  expect.f64(-1234.5678);
  for (double x : v3) expect.f64(x);
  for (double x : v6) expect.f64(x);
  for (auto x : i6) expect.i32(static_cast<std::int32_t>(x));
  for (auto x : u6) expect.u32(static_cast<std::uint32_t>(x));
  const Bytes want = expect.finish();

  std::uint8_t buf[1024];
  rtde::DataWriter w(buf, sizeof buf, recipe);
  w.setInt(0, 7);  // any nonzero BOOL is written as 1
  w.setInt(1, 0xA5);
  w.setInt(2, 0x12345678);
  w.setUint64(3, 0x0123456789ABCDEFull);
  w.setInt(4, -123456789);
  w.setDouble(5, -1234.5678);
  w.setVector(6, v3);
  w.setVector(7, v6);
  w.setIntVector(8, i6);
  w.setIntVector(9, u6);
  ASSERT_EQ(w.finish(), want.size());
  EXPECT_EQ(Bytes(buf, buf + want.size()), want);

  rtde::DataReader r;
  ASSERT_TRUE(r.bind(recipe, view(want)));
  EXPECT_EQ(r.getInt(0), 1);
  EXPECT_EQ(r.getInt(1), 0xA5);
  EXPECT_EQ(r.getInt(2), 0x12345678);
  EXPECT_EQ(r.getUint64(3), 0x0123456789ABCDEFull);
  EXPECT_EQ(r.getInt(4), -123456789);
  EXPECT_EQ(r.getDouble(5), -1234.5678);
  double g3[3], g6[6];
  r.getVector(6, g3);
  r.getVector(7, g6);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(g3[i], v3[i]);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(g6[i], v6[i]);
  std::int64_t gi[6], gu[6];
  r.getIntVector(8, gi);
  r.getIntVector(9, gu);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(gi[i], i6[i]);
    EXPECT_EQ(gu[i], u6[i]);
  }

  // Wrong recipe id, wrong size, wrong type letter.
  Bytes other = want;
  other[3] = 4;
  EXPECT_FALSE(r.bind(recipe, view(other)));
  Bytes shorter(want.begin(), want.end() - 1);
  EXPECT_FALSE(r.bind(recipe, view(shorter)));
  Bytes text = want;
  text[2] = 'M';
  EXPECT_FALSE(r.bind(recipe, view(text)));
}

// Byte vectors of the UR Client Library's tests (test_rtde_data_package.cpp): an input package
// with one UINT32 = 1 under recipe 1, and a v2 output package of timestamp and actual_q.
TEST(RtdeCodec, MatchesPublishedPackageBytes) {
  rtde::Recipe in;
  in.id = 1;
  ASSERT_TRUE(in.add(rtde::DataType::kUint32));
  std::uint8_t buf[64];
  rtde::DataWriter w(buf, sizeof buf, in);
  w.setInt(0, 1);
  ASSERT_EQ(w.finish(), 8u);
  EXPECT_EQ(Bytes(buf, buf + 8), (Bytes{0x00, 0x08, 0x55, 0x01, 0x00, 0x00, 0x00, 0x01}));

  const Bytes payload = {0x01, 0x40, 0xd0, 0x75, 0x8c, 0x49, 0xba, 0x5e, 0x35, 0xbf, 0xf9, 0x9c,
                         0x77, 0xd1, 0x10, 0xb4, 0x60, 0xbf, 0xfb, 0xa2, 0x33, 0xd1, 0x10, 0xb4,
                         0x60, 0xc0, 0x01, 0x9f, 0xbe, 0x68, 0x88, 0x5a, 0x30, 0xbf, 0xe9, 0xdb,
                         0x22, 0xa2, 0x21, 0x68, 0xc0, 0x3f, 0xf9, 0x85, 0x87, 0xa0, 0x00, 0x00,
                         0x00, 0xbf, 0x9f, 0xbe, 0x74, 0x44, 0x2d, 0x18, 0x00};
  rtde::Recipe out;
  out.id = 1;
  ASSERT_EQ(rtde::parseTypeList("DOUBLE,VECTOR6D", out, nullptr), rtde::RecipeStatus::kOk);
  rtde::PackageView p;
  p.type = 'U';
  p.payload = payload.data();
  p.size = payload.size();
  rtde::DataReader r;
  ASSERT_TRUE(r.bind(out, p));
  EXPECT_NEAR(r.getDouble(0), 16854.1919, 1e-4);
  double q[6];
  r.getVector(1, q);
  const double expect[6] = {-1.6007, -1.7271, -2.203, -0.808, 1.5951, -0.031};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(q[i], expect[i], 1e-4);
}

TEST(RtdeCodec, TypeListsReportNotFoundAndInUseByIndex) {
  rtde::Recipe r;
  std::size_t bad = 99;
  EXPECT_EQ(rtde::parseTypeList("DOUBLE,NOT_FOUND,INT32", r, &bad), rtde::RecipeStatus::kNotFound);
  EXPECT_EQ(bad, 1u);
  EXPECT_EQ(rtde::parseTypeList("INT32,INT32,IN_USE", r, &bad), rtde::RecipeStatus::kInUse);
  EXPECT_EQ(bad, 2u);
  EXPECT_EQ(rtde::parseTypeList("FLOAT", r, &bad), rtde::RecipeStatus::kBadType);
  EXPECT_EQ(rtde::parseTypeList("", r, &bad), rtde::RecipeStatus::kBadType);
  std::string many;
  for (int i = 0; i < 49; ++i) many += i == 0 ? "BOOL" : ",BOOL";
  EXPECT_EQ(rtde::parseTypeList(many, r, &bad), rtde::RecipeStatus::kTooMany);
  for (const char* n : {"BOOL", "UINT8", "UINT32", "UINT64", "INT32", "DOUBLE", "VECTOR3D",
                        "VECTOR6D", "VECTOR6INT32", "VECTOR6UINT32"}) {
    rtde::DataType t{};
    ASSERT_TRUE(rtde::parseDataType(n, t)) << n;
    EXPECT_EQ(rtde::dataTypeName(t), n);
  }
}

TEST(RtdeFramer, CutsSplitAndCoalescedStreams) {
  Bytes stream;
  std::vector<Bytes> packages = {
      ref::acceptReply(ref::kV, true), ref::urControlVersion(5, 10, 0, 0),
      ref::textMessage("hi", "src", 3), ref::setupReply(ref::kO, 1, "DOUBLE,VECTOR6D")};
  for (int i = 0; i < 20; ++i) {
    for (const Bytes& p : packages) stream.insert(stream.end(), p.begin(), p.end());
  }
  std::mt19937 rng(7);
  for (int pass = 0; pass < 3; ++pass) {
    rtde::Framer f;
    std::size_t seen = 0;
    for (std::size_t i = 0; i < stream.size();) {
      const std::size_t n = pass == 0 ? 1 : pass == 1 ? stream.size() : 1 + rng() % 40;
      const std::size_t k = std::min(n, stream.size() - i);
      ASSERT_EQ(f.push(stream.data() + i, k), k);
      i += k;
      rtde::PackageView p;
      while (f.next(p)) {
        const Bytes& want = packages[seen % packages.size()];
        ASSERT_EQ(p.type, want[2]);
        ASSERT_EQ(Bytes(p.payload, p.payload + p.size), Bytes(want.begin() + 3, want.end()));
        ++seen;
      }
    }
    EXPECT_EQ(seen, 80u) << "pass " << pass;
    EXPECT_FALSE(f.broken());
  }
}

TEST(RtdeFramer, BadHeadersBreakTheStream) {
  for (const Bytes& junk :
       {Bytes{0x00, 0x02, 'V'}, Bytes{0x20, 0x00, 'U'}, Bytes{0x00, 0x04, 'X', 0}}) {
    rtde::Framer f;
    f.push(junk.data(), junk.size());
    rtde::PackageView p;
    EXPECT_FALSE(f.next(p));
    EXPECT_TRUE(f.broken());
    EXPECT_EQ(f.counters().bad_headers, 1u);
    const Bytes good = ref::start();
    f.push(good.data(), good.size());
    EXPECT_FALSE(f.next(p));  // stays broken until reset
    f.reset();
    f.push(good.data(), good.size());
    EXPECT_TRUE(f.next(p));
  }
}

TEST(RtdeVariables, KnowsTheGuidesNamesTypesAndRegisterRanges) {
  using rtde::DataType;
  using rtde::Direction;
  DataType t{};
  EXPECT_TRUE(rtde::lookupVariable("timestamp", Direction::kOutput, t));
  EXPECT_EQ(t, DataType::kDouble);
  EXPECT_TRUE(rtde::lookupVariable("actual_TCP_pose", Direction::kOutput, t));
  EXPECT_EQ(t, DataType::kVector6d);
  EXPECT_TRUE(rtde::lookupVariable("joint_mode", Direction::kOutput, t));
  EXPECT_EQ(t, DataType::kVector6Int32);
  EXPECT_TRUE(rtde::lookupVariable("runtime_state", Direction::kOutput, t));
  EXPECT_EQ(t, DataType::kUint32);
  EXPECT_TRUE(rtde::lookupVariable("actual_digital_input_bits", Direction::kOutput, t));
  EXPECT_EQ(t, DataType::kUint64);
  EXPECT_TRUE(rtde::lookupVariable("speed_slider_fraction", Direction::kInput, t));
  EXPECT_EQ(t, DataType::kDouble);
  EXPECT_FALSE(rtde::lookupVariable("timestamp", Direction::kInput, t));
  EXPECT_FALSE(rtde::lookupVariable("actual_TCP_pose ", Direction::kOutput, t));

  EXPECT_TRUE(rtde::lookupVariable("input_int_register_0", Direction::kInput, t));
  EXPECT_EQ(t, DataType::kInt32);
  EXPECT_TRUE(rtde::lookupVariable("input_int_register_47", Direction::kInput, t));
  EXPECT_FALSE(rtde::lookupVariable("input_int_register_48", Direction::kInput, t));
  EXPECT_FALSE(rtde::lookupVariable("input_int_register_07", Direction::kInput, t));
  EXPECT_TRUE(rtde::lookupVariable("input_double_register_32", Direction::kInput, t));
  EXPECT_EQ(t, DataType::kDouble);
  EXPECT_TRUE(rtde::lookupVariable("input_bit_register_64", Direction::kInput, t));
  EXPECT_EQ(t, DataType::kBool);
  EXPECT_FALSE(rtde::lookupVariable("input_bit_register_63", Direction::kInput, t));
  EXPECT_FALSE(rtde::lookupVariable("input_bit_register_128", Direction::kInput, t));
  EXPECT_FALSE(rtde::lookupVariable("output_int_register_24", Direction::kInput, t));
  EXPECT_TRUE(rtde::lookupVariable("output_int_register_24", Direction::kOutput, t));
  EXPECT_TRUE(rtde::lookupVariable("input_int_register_24", Direction::kOutput, t));
}

TEST(RtdeControlProgram, ScriptRoundTripsAndRejectsAnyOtherText) {
  const std::string text = rtde::formatControlScript(25.0, 0.002);
  EXPECT_EQ(text.rfind("def petmoco_rtde_control():\n", 0), 0u);
  EXPECT_NE(text.find("rtde_set_watchdog(\"input_int_register_25\", 25.0, \"stop\")"),
            std::string::npos);
  EXPECT_NE(text.find("speedl(xd, a, 0.002, read_input_float_register(32))"), std::string::npos);
  EXPECT_EQ(text.substr(text.size() - 4), "end\n");
  double hz = 0, step = 0;
  ASSERT_TRUE(rtde::parseControlScript(text, hz, step));
  EXPECT_EQ(hz, 25.0);
  EXPECT_EQ(step, 0.002);
  // CRLF line ends are fine; a changed statement, a changed register or a different step in one
  // place only are not.
  std::string crlf;
  for (char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  EXPECT_TRUE(rtde::parseControlScript(crlf, hz, step));
  std::string changed = text;
  changed.replace(changed.find("stopl(a)"), 8, "stopj(a)");
  EXPECT_FALSE(rtde::parseControlScript(changed, hz, step));
  changed = text;
  changed.replace(changed.find("register(31)"), 12, "register(33)");
  EXPECT_FALSE(rtde::parseControlScript(changed, hz, step));
  changed = text;
  changed.replace(changed.rfind("0.002"), 5, "0.008");
  EXPECT_FALSE(rtde::parseControlScript(changed, hz, step));
  EXPECT_FALSE(rtde::parseControlScript("def foo():\n  sync()\nend\n", hz, step));
  EXPECT_FALSE(rtde::parseControlScript(text + "speedl([1,0,0,0,0,0], 1, 1)\n", hz, step));
}

TEST(RtdeControlProgram, CommandsBecomeLimitedRegisterValues) {
  petmoco::ur::CommandLimits limits;
  petmoco::ur::SpeedL s;
  s.twist = {1.0, 0.0, 0.0, 0.0, 0.0, 0.0};  // above 0.5 m/s: scaled
  s.acceleration = 5.0;
  s.time_s = 0.032;
  bool clamped = false, stop = false;
  rtde::ControlRegisters r = rtde::toControlRegisters(s, limits, 41, &clamped, &stop);
  EXPECT_EQ(r.command, rtde::ControlCommand::kSpeedL);
  EXPECT_EQ(r.sequence, 41);
  EXPECT_DOUBLE_EQ(r.twist[0], 0.5);
  EXPECT_EQ(r.acceleration, 5.0);
  EXPECT_EQ(r.time_s, 0.032);
  EXPECT_EQ(r.angular_acceleration, 5.0);  // aRot defaults to a
  EXPECT_TRUE(clamped);
  EXPECT_FALSE(stop);

  s.twist[2] = std::nan("");
  r = rtde::toControlRegisters(s, limits, 42, &clamped, &stop);
  EXPECT_EQ(r.command, rtde::ControlCommand::kStopL);
  EXPECT_EQ(r.acceleration, limits.fallback_stop_deceleration);
  EXPECT_TRUE(stop);

  r = rtde::toControlRegisters(petmoco::ur::StopJ{50.0}, limits, 43, &clamped, &stop);
  EXPECT_EQ(r.command, rtde::ControlCommand::kStopJ);
  EXPECT_EQ(r.acceleration, limits.max_stop_deceleration);
  EXPECT_TRUE(clamped);
  EXPECT_EQ(rtde::controlInputRecipe().substr(0, 43),
            "input_int_register_24,input_int_register_25");
}

}  // namespace
