// SPDX-License-Identifier: MIT
// RtdeSession: the controller side of one RTDE connection (protocol 2): version negotiation,
// controller version, output/input recipes, start/pause, data packages at the output frequency,
// input packages into the controller's registers. Transport-free: the TCP server and the
// in-process stream feed it bytes and send what it queues.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "petmoco/ur/rtde_protocol.hpp"
#include "petmoco/ursim/controller.hpp"

namespace petmoco::ursim {

/// Counters of one session.
struct RtdeSessionStats {
  std::uint64_t packages_in = 0;
  std::uint64_t data_packages_out = 0;
  std::uint64_t input_packages = 0;      ///< Accepted input data packages.
  std::uint64_t bad_input_packages = 0;  ///< Unknown recipe id or wrong size.
  std::uint64_t refused = 0;             ///< Requests answered with a refusal or an error message.
  std::uint64_t text_messages_in = 0;
};

/// Which input variables a session holds (two sessions cannot write the same variable: the
/// second one's setup reply says IN_USE).
class RtdeInputOwnership {
 public:
  /// True if `session` may take `name` (free or already its own); then it is its own.
  /// `newly` (optional) says whether it was free before.
  bool claim(std::string_view name, const void* session, bool* newly = nullptr);
  void release(std::string_view name, const void* session);
  void releaseAll(const void* session);

 private:
  std::vector<std::pair<std::string, const void*>> owners_;
};

class RtdeSession {
 public:
  /// `ownership` is shared by the sessions of one controller (may be nullptr: no IN_USE checks).
  RtdeSession(UrController& controller, RtdeInputOwnership* ownership);
  ~RtdeSession();
  RtdeSession(const RtdeSession&) = delete;
  RtdeSession& operator=(const RtdeSession&) = delete;

  /// Bytes from the client; replies are queued in output(). `arrival_s` is the controller time
  /// the bytes arrived (NaN: now), used for the register writes of input packages.
  void receive(const std::uint8_t* data, std::size_t n, double arrival_s);
  /// The bounded form of receive() for a server that must not let one client take its cycle:
  /// room() bytes fit now; feed() takes at most that many (returns how many it took);
  /// process() handles the complete packages fed so far until `budget` work units are spent (a
  /// setup package costs kSetupCost, any other 1) and returns the units spent. What is left is
  /// handled by the next process().
  static constexpr std::size_t kSetupCost = 16;
  std::size_t room() noexcept { return framer_.writable(); }
  std::size_t feed(const std::uint8_t* data, std::size_t n) noexcept {
    return framer_.push(data, n);
  }
  std::size_t process(std::size_t budget, double arrival_s);
  /// Call after every controller cycle: queues a data package when synchronising and the output
  /// frequency's turn has come.
  void onCycle();
  /// Bytes to send to the client; the caller removes what it sent.
  std::vector<std::uint8_t>& output() noexcept { return out_; }
  /// The client broke the framing (bad header); the transport should close the connection.
  bool broken() const noexcept { return framer_.broken(); }
  bool started() const noexcept { return started_; }
  double outputFrequency() const noexcept { return frequency_hz_; }
  const RtdeSessionStats& stats() const noexcept { return stats_; }

 private:
  struct OutputField {
    std::string name;
    ur::rtde::DataType type;
  };
  struct InputField {
    ur::rtde::DataType type;
    bool is_register;
    ur::rtde::RegisterKind kind;
    std::uint8_t index;
  };
  struct InputRecipe {
    ur::rtde::Recipe recipe;
    std::vector<InputField> fields;
  };

  void handle(const ur::rtde::PackageView& p, double arrival_s);
  void setupOutputs(const ur::rtde::PackageView& p);
  void setupInputs(const ur::rtde::PackageView& p);
  void inputData(const ur::rtde::PackageView& p, double arrival_s);
  void queue(std::size_t n);
  void message(const std::string& text, ur::rtde::MessageLevel level);
  void writeOutputField(ur::rtde::DataWriter& w, std::size_t i) const;

  UrController& controller_;
  RtdeInputOwnership* ownership_;
  ur::rtde::Framer framer_;
  bool negotiated_ = false;
  bool started_ = false;
  double frequency_hz_ = 0.0;
  double phase_ = 0.0;
  ur::rtde::Recipe output_recipe_{};
  std::vector<OutputField> output_fields_;
  std::vector<InputRecipe> inputs_;
  std::vector<std::uint8_t> out_;
  std::vector<std::uint8_t> scratch_;
  std::vector<RegisterWrite> writes_;
  RtdeSessionStats stats_{};
};

}  // namespace petmoco::ursim
