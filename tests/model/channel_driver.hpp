// SPDX-License-Identifier: MIT
// Test helper: drives one model channel with raw line levels and counts the clock edges.
#pragma once

#include <cstdint>

#include "petmoco/model/enc_channel.hpp"
#include "petmoco/plant/string_encoder.hpp"

namespace petmoco::model::testing {

/// Holds the raw inputs of one channel; every step() is one rising edge with those inputs.
/// Convention used in every derivation: the first step() after a level is set is "edge 0", the
/// edge that first samples it (s1_q). With filter length N the level reaches filt_q at edge N+2
/// and the count and the edge-timing queue take it at edge N+3 (docs/rtl.md §1-§3).
class ChannelDriver {
 public:
  explicit ChannelDriver(const EncChannelParams& params = {}) : ch_(params) {}

  void step(int n = 1) {
    for (int i = 0; i < n; ++i) {
      ch_.step(in_);
      in_.load = false;
      in_.ctrl_we = false;
    }
  }
  /// Set A/B to the quadrature state of x4 position p (the plant's convention).
  void setPosition(std::int64_t p) {
    const plant::QuadratureLevels l = plant::levelsAt(p, 0);
    in_.a = l.a;
    in_.b = l.b;
  }
  /// Set the position and hold it for `hold` edges.
  void moveTo(std::int64_t p, int hold) {
    setPosition(p);
    step(hold);
  }
  void setLines(bool a, bool b) {
    in_.a = a;
    in_.b = b;
  }
  void setIndex(bool index) { in_.index = index; }
  /// The next step() carries an ENC_LOAD write.
  void load(std::uint32_t value) {
    in_.load = true;
    in_.load_value = value;
  }
  /// The next step() carries an INDEX_STATUS write.
  void ctrl(std::uint32_t wdata) {
    in_.ctrl_we = true;
    in_.ctrl_wdata = wdata;
  }
  void reset() {
    EncChannelInputs r = in_;
    r.rst = true;
    ch_.step(r);
  }

  const EncChannel& ch() const { return ch_; }
  const EncChannelState& st() const { return ch_.state(); }
  std::uint32_t count() const { return ch_.state().count; }

 private:
  EncChannel ch_;
  EncChannelInputs in_;
};

}  // namespace petmoco::model::testing
