// SPDX-License-Identifier: MIT
// The lab's records as the run's CSV logs (app/run_log.hpp: the schema hardware runs write too):
// encoder.csv, ur5.csv, ur3.csv, replay.csv, and truth.csv (simulation only).
#pragma once

#include <string>

#include "petmoco/app/run_log.hpp"
#include "petmoco/cosim/lab.hpp"

namespace petmoco::cosim {

class LabLogger : public LabObserver {
 public:
  /// Creates the five files in `dir` (which must exist). @throws ConfigError.
  LabLogger(const std::string& dir, const kin::StringPlatform& platform);
  void onEncoder(const EncoderRecord& r) override;
  void onUr5(const Ur5Record& r) override;
  void onUr3(const Ur3Record& r) override;
  void onReplay(const app::HeadReplayStep& s) override;
  /// Rows not written so far: a row whose write failed and every row after it in that file, and
  /// a file whose flush failed (the files are flushed every 0.1 s of the run, as on hardware, so
  /// a full disk shows within 0.1 s, not at close). The Lab latches kLogFailed on any loss.
  std::uint64_t rowsLost() const override { return lost_; }
  /// Closes every file. @throws ConfigError naming the file if a write failed.
  void close();

 private:
  void count(bool written);
  /// Flushes every file every 0.1 s of the run's time.
  void flushAt(std::int64_t t_ns);
  kin::Vector6 cpm_;
  app::CsvFile encoder_, ur5_, ur3_, replay_, truth_;
  std::uint64_t ur3_seq_ = 0;
  std::uint64_t lost_ = 0;
  std::int64_t next_flush_ns_ = 0;
};

}  // namespace petmoco::cosim
