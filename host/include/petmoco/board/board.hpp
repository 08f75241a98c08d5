// SPDX-License-Identifier: MIT
// A petmoco board (Rev 7 FPGA1394 V2, 8 encoder channels): discovery as the dVRK host does it,
// register access, encoder preload, index homing, watchdog, power, and the real-time feedback read.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "petmoco/board/feedback.hpp"
#include "petmoco/net/client.hpp"
#include "petmoco/net/transport.hpp"
#include "petmoco/proto/registers.hpp"

namespace petmoco::board {

/// Board registers (channel 0 of the main space; docs/registers.md).
enum class BoardReg : std::uint16_t {
  kStatus = proto::board_reg::kStatus,
  kPhyCtrl = proto::board_reg::kPhyCtrl,
  kPhyData = proto::board_reg::kPhyData,
  kTimeout = proto::board_reg::kTimeout,
  kVersion = proto::board_reg::kVersion,
  kTempSns = proto::board_reg::kTempSns,
  kFVersion = proto::board_reg::kFVersion,
  kDigIn = proto::board_reg::kDigIn,
  kIpAddr = proto::board_reg::kIpAddr,
  kEthRes = proto::board_reg::kEthRes,
  kDebug = proto::board_reg::kDebug,
};

/// Encoder channel registers (offsets of channels 1..8).
enum class ChannelReg : std::uint16_t {
  kLoad = proto::enc_reg::kLoad,
  kData = proto::enc_reg::kData,
  kPeriod = proto::enc_reg::kPeriod,
  kQtr1 = proto::enc_reg::kQtr1,
  kQtr5 = proto::enc_reg::kQtr5,
  kRun = proto::enc_reg::kRun,
  kIndexLatch = proto::enc_reg::kIndexLatch,
  kIndexStatus = proto::enc_reg::kIndexStatus,
};

/// What discovery found (BasePort::ScanNodes of jhu-cisst/mechatronics-software).
struct BoardInfo {
  std::uint8_t board_id = 0;      ///< STATUS [27:24] = FireWire node
  std::uint32_t hardware = 0;     ///< VERSION, e.g. 0x44514C41
  std::string hardware_name;      ///< VERSION as 4 characters, "DQLA"
  std::uint32_t firmware = 0;     ///< FVERSION (7)
  int fpga_version = 0;           ///< from ETHRES [31:30]: 10 = V2, 01 = V3 (else 1)
  int num_channels = 0;           ///< STATUS [31:28]
  std::uint32_t status = 0;       ///< STATUS as read by the unicast scan
  std::uint32_t ethres = 0;       ///< ETHRES
  std::uint32_t ip_register = 0;  ///< IPADDR after the assignment (first octet in [7:0])
  std::uint32_t debug = 0;        ///< register 15 (0 on our board)
};

/// INDEX_STATUS of one channel (docs/registers.md).
struct IndexStatus {
  std::uint16_t error_count = 0;  ///< [31:16] encoder errors, saturating
  bool error = false;             ///< [15] an illegal transition since the last clear
  bool homed = false;             ///< [9] an armed index edge preloaded the count
  bool armed = false;             ///< [8] homing armed
  bool index_level = false;       ///< [7] debounced I
  bool b_level = false;           ///< [6] debounced B
  bool a_level = false;           ///< [5] debounced A
  bool index_valid = false;       ///< [4] an index edge since the last clear
  std::uint8_t index_count = 0;   ///< [3:0]
};
IndexStatus decodeIndexStatus(std::uint32_t value) noexcept;

struct BoardOptions {
  /// The board to talk to (rotary switch = node). -1: the id the broadcast STATUS read reports.
  int board_id = -1;
  /// Reply timeout of register access after discovery (the stock host: 20 ms).
  std::chrono::microseconds timeout{20000};
  /// Reply timeout of each discovery read. The stock host's 20 ms failed about one start in three
  /// on a loaded host; docs/safety.md gives the measured round trips behind this default.
  std::chrono::microseconds discovery_timeout{100000};
  /// Attempts per discovery read (a timeout is retried; a wrong answer is not).
  int discovery_attempts = 3;
  /// Reply timeout of readFeedback().
  std::chrono::microseconds feedback_timeout{1000};
  /// Assign the board's IP by a broadcast write of IPADDR, as the stock host does, before the
  /// reads.
  bool assign_ip = true;
  /// Pause after the IP write (the stock host sleeps 200 ms; a board applies it at once).
  std::chrono::milliseconds ip_settle{0};
  FeedbackConfig feedback;
  std::chrono::milliseconds tl_quarantine{100};
};

/// Discovery over `transport` as the stock host does it (BasePort::ScanNodes of
/// jhu-cisst/mechatronics-software; its first seven datagrams for one node):
/// broadcast write of `board_ip` to IPADDR (node 0x3F), broadcast reads of VERSION, STATUS,
/// FVERSION and ETHRES with NOFORWARD, then unicast reads of VERSION, FVERSION, ETHRES, STATUS,
/// DEBUG and IPADDR of the board. Checks the hardware string (QLA1, dRA1, DQLA, BCFG, TEST), that
/// the firmware is 7 (the layout this library decodes) and that the board reports 8 channels.
/// Each read waits options.discovery_timeout and is tried options.discovery_attempts times.
/// @throws TimeoutError ("no reply from node N in X ms after K attempts") if a read is never
///         answered; ProtocolError if the board is not one this library can decode, or answers
///         with extra data only; NetworkError if sending fails; ConfigError for bad options.
BoardInfo discover(net::Transport& transport, std::uint32_t board_ip, const BoardOptions& options);

class Board {
 public:
  /// Opens a UDP socket to `ip`:`port` (broadcasts to the dVRK-derived broadcast address on the
  /// same port) and runs discover().
  /// @throws ConfigError (bad address), NetworkError, TimeoutError, ProtocolError.
  static std::unique_ptr<Board> open(const std::string& ip, std::uint16_t port = proto::kUdpPort,
                                     const BoardOptions& options = {});

  /// Runs discover() over a transport the caller keeps alive (in-process co-simulation, tests).
  /// `board_ip` (host order) is what the IP assignment writes.
  /// @throws as discover().
  Board(net::Transport& transport, std::uint32_t board_ip, const BoardOptions& options = {});
  ~Board();
  Board(const Board&) = delete;
  Board& operator=(const Board&) = delete;

  const BoardInfo& info() const noexcept { return info_; }
  std::uint8_t node() const noexcept { return info_.board_id; }
  const BoardOptions& options() const noexcept { return options_; }

  // Register access (set-up path: throws).
  /// @throws TimeoutError, ProtocolError (extra-data-only reply), NetworkError.
  std::uint32_t readQuadlet(std::uint16_t address);
  std::uint32_t readQuadlet(BoardReg reg) { return readQuadlet(static_cast<std::uint16_t>(reg)); }
  /// @throws ConfigError if `channel` is not 1..8; as readQuadlet(address).
  std::uint32_t readQuadlet(int channel, ChannelReg reg);
  /// @throws NetworkError if the request could not be sent.
  void writeQuadlet(std::uint16_t address, std::uint32_t value);
  void writeQuadlet(BoardReg reg, std::uint32_t value) {
    writeQuadlet(static_cast<std::uint16_t>(reg), value);
  }
  void writeQuadlet(int channel, ChannelReg reg, std::uint32_t value);
  /// Block read of `nquads` registers from `address` (block reads away from 0 read registers).
  /// @throws as readQuadlet.
  void readBlock(std::uint16_t address, std::uint32_t* quadlets, std::size_t nquads);

  // The same without exceptions.
  net::Status tryReadQuadlet(std::uint16_t address, std::uint32_t& value) noexcept;
  net::Status tryWriteQuadlet(std::uint16_t address, std::uint32_t value) noexcept;

  // Encoders.
  /// Sets channel `channel` (1..8) to `counts` (signed, -0x800000..0x7FFFFF): ENC_LOAD = counts +
  /// 0x800000 loads the count and the homing preload and clears the overflow flag.
  /// @throws ConfigError if channel or counts is out of range; NetworkError.
  void preloadEncoder(int channel, std::int32_t counts);
  /// Arms index homing: the next index edge loads the count with the preload (preloadEncoder sets
  /// it) and disarms. `clear` also clears the index counter, homed and the error count (0x101).
  void armIndexHoming(int channel, bool clear = false);
  /// Clears the index counter, index valid, homed, the error flag and count (INDEX_STATUS = 1;
  /// this also disarms homing: every INDEX_STATUS write sets [8] to its bit 8).
  void clearIndex(int channel);
  IndexStatus readIndexStatus(int channel);

  // Watchdog and power.
  /// Watchdog period in seconds: rounded to 5.208 us ticks (256 sysclk), 0 = off, at most
  /// 0xFFFF ticks (0.3413 s). Returns the ticks written.
  /// @throws ConfigError if negative, not finite, above the maximum, or so small it rounds to 0.
  std::uint16_t setWatchdogPeriod(double seconds);
  double readWatchdogPeriod();  ///< TIMEOUT [15:0] in seconds
  /// Power enable, then (if `amps`) every amp enable (an amp can only be enabled once power is on).
  void powerOn(bool amps = true);
  /// Every amp off and power off.
  void powerOff();
  void setRelay(bool on);

  // Real-time path: no allocation, no exception, no lock.
  /// One 60-quadlet block read at address 0, decoded into `out`. On failure `out.valid` is false,
  /// `out.read_status` says why and the other fields are not a new sample.
  ReadStatus readFeedback(Feedback& out) noexcept;

  net::Client& client() noexcept { return client_; }
  const net::ClientCounters& counters() const noexcept { return client_.counters(); }

 private:
  Board(std::unique_ptr<net::Transport> owned, net::Transport& transport, std::uint32_t board_ip,
        const BoardOptions& options);
  static std::uint16_t channelAddress(int channel, ChannelReg reg);
  void applyTimeout(std::chrono::microseconds timeout) noexcept;

  std::unique_ptr<net::Transport> owned_transport_;
  net::Transport& transport_;
  BoardOptions options_;
  BoardInfo info_;
  net::Client client_;
  std::chrono::microseconds current_timeout_{0};
  std::uint64_t time_ticks_ = 0;
  std::uint64_t sequence_ = 0;
  std::uint64_t failures_ = 0;
};

/// The four characters of a hardware version ("DQLA"); '?' for non-printable bytes.
std::string hardwareName(std::uint32_t version);

}  // namespace petmoco::board
