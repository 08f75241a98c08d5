// SPDX-License-Identifier: MIT
// Owns one Verilated model and its VerilatedContext, and drives its clock from C++.
#pragma once

#include <verilated.h>

#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>

#ifdef PETMOCO_RTL_TRACE
#include <verilated_fst_c.h>
#endif

namespace petmoco::rtl {

/// A Verilated top with ports `clk_i` and `rst_i`. The initial state of every register is
/// randomized from `seed` (as on an FPGA where nothing is known before reset). If the build has
/// PETMOCO_RTL_TRACE and the environment variable PETMOCO_FST names a file, every edge is traced
/// (from cycle PETMOCO_FST_FROM on, if set).
template <class Top>
class RtlSim {
 public:
  explicit RtlSim(std::uint32_t seed) : context_(std::make_unique<VerilatedContext>()) {
    context_->randReset(2);
    context_->randSeed(static_cast<int>(seed & 0x7FFFFFFF));
    context_->debug(0);
    top_ = std::make_unique<Top>(context_.get(), "top");
    top_->clk_i = 0;
    top_->rst_i = 0;
#ifdef PETMOCO_RTL_TRACE
    if (const char* path = std::getenv("PETMOCO_FST"); path != nullptr && *path != '\0') {
      context_->traceEverOn(true);
      trace_ = std::make_unique<VerilatedFstC>();
      top_->trace(trace_.get(), 99);
      trace_->open(path);
      // PETMOCO_FST_FROM=N: dump only from cycle N on (long runs).
      if (const char* from = std::getenv("PETMOCO_FST_FROM"); from != nullptr && *from != '\0') {
        trace_from_ = std::strtoull(from, nullptr, 10);
      }
    }
#endif
    top_->eval();
  }

  RtlSim(const RtlSim&) = delete;
  RtlSim& operator=(const RtlSim&) = delete;

  ~RtlSim() {
#ifdef PETMOCO_RTL_TRACE
    if (trace_) trace_->close();
#endif
    top_->final();
  }

  /// The model's ports: set inputs, then tick().
  Top& top() { return *top_; }

  /// One rising clock edge with the inputs as set, then the falling edge. After it, outputs
  /// show the registers' new values.
  void tick() {
    top_->clk_i = 1;
    top_->eval();
    dump();
    top_->clk_i = 0;
    top_->eval();
    dump();
    ++cycles_;
  }

  /// Hold reset for `n` edges (the model must be reset alongside).
  void reset(int n = 1) {
    top_->rst_i = 1;
    for (int i = 0; i < n; ++i) tick();
    top_->rst_i = 0;
  }

  std::uint64_t cycles() const { return cycles_; }

 private:
  void dump() {
#ifdef PETMOCO_RTL_TRACE
    if (trace_ && cycles_ >= trace_from_) trace_->dump(context_->time());
#endif
    context_->timeInc(1);
  }

  std::unique_ptr<VerilatedContext> context_;
  std::unique_ptr<Top> top_;
#ifdef PETMOCO_RTL_TRACE
  std::unique_ptr<VerilatedFstC> trace_;
  std::uint64_t trace_from_ = 0;
#endif
  std::uint64_t cycles_ = 0;
};

}  // namespace petmoco::rtl
