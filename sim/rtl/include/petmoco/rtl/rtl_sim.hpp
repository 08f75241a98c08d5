// SPDX-License-Identifier: MIT
// Owns one Verilated model and its VerilatedContext, and drives its clock from C++: one
// evaluation per clock cycle (the firmware has no falling-edge logic).
#pragma once

#include <verilated.h>

#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>

#ifdef PETMOCO_RTL_TRACE
#include <verilated_fst_c.h>
#endif

namespace petmoco::rtl {

namespace detail {

/// Verilator detects a rising clock edge by comparing the clock with its value at the previous
/// evaluation, kept in the model's root. One evaluation per cycle sets the clock high and
/// evaluates, then sets it low and tells the model so by writing that previous value directly
/// instead of evaluating again (nothing in the firmware runs on the falling edge). The name of
/// the previous value depends on the Verilator version; where none is known, two evaluations
/// per cycle are made.
template <class Root, class = void>
struct ClockPrev {
  static constexpr bool kKnown = false;
  static void setLow(Root&) {}
};
template <class Root>
struct ClockPrev<Root, std::void_t<decltype(std::declval<Root&>().__Vtrigrprev__TOP__clk_i)>> {
  static constexpr bool kKnown = true;  // Verilator 5.00x
  static void setLow(Root& r) { r.__Vtrigrprev__TOP__clk_i = 0; }
};

}  // namespace detail

/// A Verilated top with ports `clk_i` and `rst_i`; include the model's root header
/// (`V<top>___024root.h`) before this one's use. The initial state of every register is
/// randomized from `seed` (as on an FPGA where nothing is known before reset). If the build has
/// PETMOCO_RTL_TRACE and the environment variable PETMOCO_FST names a file, every edge is traced
/// (from cycle PETMOCO_FST_FROM on, if set), with two evaluations per cycle so that the trace
/// shows the clock.
template <class Top>
class RtlSim {
  using Root = std::remove_pointer_t<std::remove_cv_t<decltype(std::declval<Top&>().rootp)>>;
  static_assert(sizeof(Root) > 0, "include the model's V<top>___024root.h");

 public:
  /// True when a cycle costs one evaluation (the Verilator version's clock-edge state is known).
  static constexpr bool kOneEvalPerCycle = detail::ClockPrev<Root>::kKnown;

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
      two_evals_ = true;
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
    top_->clk_i = 0;
    if (kOneEvalPerCycle && !two_evals_) {
      detail::ClockPrev<Root>::setLow(*top_->rootp);
    } else {
      dump();
      top_->eval();
      dump();
    }
    ++cycles_;
  }

  /// One evaluation that stands for 1 + `extra` identical edges: the caller has set the model's
  /// skip input to `extra` (tops with quiet-cycle skipping, docs/rtl.md). Counts 1 + extra cycles.
  void tickMerged(std::uint64_t extra) {
    tick();
    cycles_ += extra;
  }

  /// Two evaluations per cycle (rising and falling edge) instead of one, for tests that compare
  /// the two ways (tracing always uses two).
  void setTwoEvalsPerCycle(bool on) { two_evals_ = on || tracing(); }

  /// Hold reset for `n` edges (the model must be reset alongside).
  void reset(int n = 1) {
    top_->rst_i = 1;
    for (int i = 0; i < n; ++i) tick();
    top_->rst_i = 0;
  }

  std::uint64_t cycles() const { return cycles_; }

 private:
  bool tracing() const {
#ifdef PETMOCO_RTL_TRACE
    return trace_ != nullptr;
#else
    return false;
#endif
  }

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
  bool two_evals_ = false;
};

}  // namespace petmoco::rtl
