// SPDX-License-Identifier: MIT
// RTDE (Real-Time Data Exchange, port 30004) protocol version 2: package header and types, data
// types, recipes, the control packages both ways, text messages and data packages.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace petmoco::ur::rtde {

/// The RTDE port of a UR controller.
inline constexpr std::uint16_t kDefaultPort = 30004;
/// The protocol version this library speaks (data packages carry a recipe id).
inline constexpr std::uint16_t kProtocolVersion = 2;
/// Every package starts with uint16 size (header included) and uint8 type, big-endian.
inline constexpr std::size_t kHeaderSize = 3;
/// Largest package built or accepted here. Setup name lists are limited to 2048 bytes by the RTDE
/// guide; type lists and data packages are smaller.
inline constexpr std::size_t kMaxPackageSize = 4096;
inline constexpr std::size_t kMaxNamesBytes = 2048;

/// Package types: the ASCII letters of the RTDE guide.
enum class PackageType : std::uint8_t {
  kRequestProtocolVersion = 86,  ///< 'V'
  kGetUrControlVersion = 118,    ///< 'v'
  kTextMessage = 77,             ///< 'M'
  kDataPackage = 85,             ///< 'U'
  kSetupOutputs = 79,            ///< 'O'
  kSetupInputs = 73,             ///< 'I'
  kStart = 83,                   ///< 'S'
  kPause = 80,                   ///< 'P'
};
bool isKnownPackageType(std::uint8_t type) noexcept;

/// Field types of a recipe, as the controller names them in setup replies.
enum class DataType : std::uint8_t {
  kBool,          ///< 1 byte, 0 or 1
  kUint8,         ///< 1 byte
  kUint32,        ///< 4 bytes
  kUint64,        ///< 8 bytes
  kInt32,         ///< 4 bytes, two's complement
  kDouble,        ///< 8 bytes, IEEE-754
  kVector3d,      ///< 3 doubles
  kVector6d,      ///< 6 doubles
  kVector6Int32,  ///< 6 int32
  kVector6Uint32  ///< 6 uint32
};
/// Bytes of one value on the wire.
std::size_t dataTypeSize(DataType type) noexcept;
/// "BOOL", "UINT8", "UINT32", "UINT64", "INT32", "DOUBLE", "VECTOR3D", "VECTOR6D",
/// "VECTOR6INT32", "VECTOR6UINT32".
std::string_view dataTypeName(DataType type) noexcept;
/// The inverse of dataTypeName; false for anything else (including NOT_FOUND and IN_USE).
bool parseDataType(std::string_view name, DataType& type) noexcept;
/// Number of scalars of a type (1, 3 or 6).
std::size_t dataTypeCount(DataType type) noexcept;

/// What a setup reply says in place of a type.
inline constexpr std::string_view kNotFoundName = "NOT_FOUND";
inline constexpr std::string_view kInUseName = "IN_USE";

/// A recipe: the ordered field types of one data package and each field's byte offset (from the
/// first byte after the recipe id). Fixed storage.
struct Recipe {
  static constexpr std::size_t kMaxFields = 48;
  std::uint8_t id = 0;
  std::size_t count = 0;
  std::array<DataType, kMaxFields> types{};
  std::array<std::uint16_t, kMaxFields> offsets{};
  std::size_t data_size = 0;  ///< Bytes of the fields (the package is 3 + 1 + data_size).

  /// Appends a field; false when full or the package would exceed kMaxPackageSize.
  bool add(DataType type) noexcept;
  void clear() noexcept;
  std::size_t packageSize() const noexcept { return kHeaderSize + 1 + data_size; }
};

/// Why a type list did not become a recipe.
enum class RecipeStatus : std::uint8_t { kOk, kNotFound, kInUse, kBadType, kTooMany };

/// Parses a setup reply's comma-separated type list into `recipe` (id left alone).
/// `bad_index` gets the index of the first field that is not a type.
RecipeStatus parseTypeList(std::string_view types, Recipe& recipe, std::size_t* bad_index) noexcept;

/// The controller software version (reply to 'v').
struct ControllerVersion {
  std::uint32_t major = 0, minor = 0, bugfix = 0, build = 0;
};

/// runtime_state values (the program state the RTDE output reports).
namespace runtime_state {
inline constexpr int kStopping = 0;
inline constexpr int kStopped = 1;
inline constexpr int kPlaying = 2;
inline constexpr int kPausing = 3;
inline constexpr int kPaused = 4;
inline constexpr int kResuming = 5;
}  // namespace runtime_state

/// Text message levels ('M').
enum class MessageLevel : std::uint8_t { kException = 0, kError = 1, kWarning = 2, kInfo = 3 };

/// A package cut from the stream; `payload` points into the caller's buffer.
struct PackageView {
  std::uint8_t type = 0;
  const std::uint8_t* payload = nullptr;
  std::size_t size = 0;  ///< Payload bytes (package size - 3).
};

// --- Encoders. Each writes one whole package into `out` and returns its size, or 0 when it does
// not fit in `capacity` (or exceeds kMaxPackageSize). None allocates or throws.

/// Client -> controller.
std::size_t encodeRequestProtocolVersion(std::uint8_t* out, std::size_t capacity,
                                         std::uint16_t version) noexcept;
std::size_t encodeGetUrControlVersion(std::uint8_t* out, std::size_t capacity) noexcept;
/// 'O' (v2): double output frequency, then the comma-separated names.
std::size_t encodeSetupOutputs(std::uint8_t* out, std::size_t capacity, double frequency_hz,
                               std::string_view names) noexcept;
/// 'I': the comma-separated names.
std::size_t encodeSetupInputs(std::uint8_t* out, std::size_t capacity,
                              std::string_view names) noexcept;
std::size_t encodeStart(std::uint8_t* out, std::size_t capacity) noexcept;
std::size_t encodePause(std::uint8_t* out, std::size_t capacity) noexcept;

/// Either way 'M' (v2): uint8 length + message, uint8 length + source, uint8 level. Text longer
/// than 255 bytes is cut.
std::size_t encodeTextMessage(std::uint8_t* out, std::size_t capacity, std::string_view message,
                              std::string_view source, MessageLevel level) noexcept;

/// Controller -> client: the uint8 accepted/success reply of 'V', 'S' and 'P'.
std::size_t encodeAcceptReply(std::uint8_t* out, std::size_t capacity, PackageType type,
                              bool accepted) noexcept;
/// 'v' reply: four uint32.
std::size_t encodeUrControlVersion(std::uint8_t* out, std::size_t capacity,
                                   const ControllerVersion& version) noexcept;
/// 'O' / 'I' reply: uint8 recipe id, then the comma-separated types.
std::size_t encodeSetupReply(std::uint8_t* out, std::size_t capacity, PackageType type,
                             std::uint8_t recipe_id, std::string_view types) noexcept;

// --- Decoders of payloads (the bytes after the 3-byte header). False on a malformed payload; the
// outputs are then untouched. Views point into the payload.

bool decodeUint16Payload(const PackageView& p, std::uint16_t& value) noexcept;  ///< 'V' request
bool decodeAcceptReply(const PackageView& p, bool& accepted) noexcept;          ///< V/S/P reply
bool decodeUrControlVersion(const PackageView& p, ControllerVersion& version) noexcept;
/// 'O' request (v2): frequency and names.
bool decodeSetupOutputsRequest(const PackageView& p, double& frequency_hz,
                               std::string_view& names) noexcept;
/// 'O' / 'I' reply: recipe id and the type list.
bool decodeSetupReply(const PackageView& p, std::uint8_t& recipe_id,
                      std::string_view& types) noexcept;
/// 'M' (v2).
bool decodeTextMessage(const PackageView& p, std::string_view& message, std::string_view& source,
                       MessageLevel& level) noexcept;

/// Splits "a,b,c" into views, calling `fn(index, name)`; returns the number of names.
template <typename Fn>
std::size_t forEachName(std::string_view list, Fn&& fn) {
  std::size_t index = 0;
  std::size_t start = 0;
  if (list.empty()) return 0;
  for (;;) {
    const std::size_t comma = list.find(',', start);
    const std::string_view name = list.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    fn(index++, name);
    if (comma == std::string_view::npos) return index;
    start = comma + 1;
  }
}

/// Reads the fields of one data package ('U') by its recipe.
class DataReader {
 public:
  /// Binds to a 'U' payload (recipe id + fields). False if the id differs or the size is not the
  /// recipe's.
  bool bind(const Recipe& recipe, const PackageView& package) noexcept;

  double getDouble(std::size_t field) const noexcept;         ///< DOUBLE
  std::int64_t getInt(std::size_t field) const noexcept;      ///< BOOL, UINT8, UINT32, INT32
  std::uint64_t getUint64(std::size_t field) const noexcept;  ///< UINT64 (others widened)
  /// VECTOR3D / VECTOR6D into `out` (3 or 6 values).
  void getVector(std::size_t field, double* out) const noexcept;
  /// VECTOR6INT32 / VECTOR6UINT32 into `out` (6 values).
  void getIntVector(std::size_t field, std::int64_t* out) const noexcept;

 private:
  const Recipe* recipe_ = nullptr;
  const std::uint8_t* data_ = nullptr;
};

/// Builds one data package ('U') by its recipe: construct, set every field, finish().
class DataWriter {
 public:
  DataWriter(std::uint8_t* out, std::size_t capacity, const Recipe& recipe) noexcept;

  void setDouble(std::size_t field, double value) noexcept;
  /// BOOL (nonzero -> 1), UINT8, UINT32, INT32 (truncated to the field's width), UINT64.
  void setInt(std::size_t field, std::int64_t value) noexcept;
  void setUint64(std::size_t field, std::uint64_t value) noexcept;
  void setVector(std::size_t field, const double* values) noexcept;
  void setIntVector(std::size_t field, const std::int64_t* values) noexcept;

  /// The package size, or 0 when it did not fit.
  std::size_t finish() const noexcept { return ok_ ? recipe_->packageSize() : 0; }

 private:
  std::uint8_t* data_ = nullptr;
  const Recipe* recipe_ = nullptr;
  bool ok_ = false;
};

/// Framing counters (monotonic).
struct FramerCounters {
  std::uint64_t packages = 0;
  std::uint64_t bad_headers = 0;  ///< Size < 3 or > kMaxPackageSize, or an unknown type.
};

/// Cuts the byte stream into packages by the size field. RTDE has no sync word, so a bad header
/// cannot be skipped reliably: the framer then reports broken() and keeps nothing (the caller
/// closes the connection). Fixed buffer; never allocates or throws.
class Framer {
 public:
  static constexpr std::size_t kCapacity = 4 * kMaxPackageSize;

  void reset() noexcept;
  std::size_t push(const std::uint8_t* data, std::size_t n) noexcept;
  std::uint8_t* writePtr() noexcept;
  std::size_t writable() noexcept;
  void commit(std::size_t n) noexcept;
  /// The next complete package (valid until the next push/writePtr/commit). False if none.
  bool next(PackageView& package) noexcept;
  bool broken() const noexcept { return broken_; }
  std::size_t buffered() const noexcept { return tail_ - head_; }
  const FramerCounters& counters() const noexcept { return counters_; }

 private:
  void compact() noexcept;
  std::size_t head_ = 0;
  std::size_t tail_ = 0;
  bool broken_ = false;
  FramerCounters counters_{};
  std::array<std::uint8_t, kCapacity> buf_{};
};

}  // namespace petmoco::ur::rtde
