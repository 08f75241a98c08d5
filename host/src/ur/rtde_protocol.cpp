// SPDX-License-Identifier: MIT
// RTDE protocol version 2 codec (UR "Real-Time Data Exchange (RTDE) Guide"): header, types,
// control packages, text messages, data packages, framing.
#include "petmoco/ur/rtde_protocol.hpp"

#include <cmath>
#include <cstring>

#include "petmoco/proto/bytes.hpp"
#include "petmoco/ur/rt_packet.hpp"

namespace petmoco::ur::rtde {
namespace {

struct TypeInfo {
  DataType type;
  std::string_view name;
  std::size_t size;
  std::size_t count;
};

constexpr std::array<TypeInfo, 10> kTypes = {{
    {DataType::kBool, "BOOL", 1, 1},
    {DataType::kUint8, "UINT8", 1, 1},
    {DataType::kUint32, "UINT32", 4, 1},
    {DataType::kUint64, "UINT64", 8, 1},
    {DataType::kInt32, "INT32", 4, 1},
    {DataType::kDouble, "DOUBLE", 8, 1},
    {DataType::kVector3d, "VECTOR3D", 24, 3},
    {DataType::kVector6d, "VECTOR6D", 48, 6},
    {DataType::kVector6Int32, "VECTOR6INT32", 24, 6},
    {DataType::kVector6Uint32, "VECTOR6UINT32", 24, 6},
}};

const TypeInfo& info(DataType t) noexcept { return kTypes[static_cast<std::size_t>(t)]; }

std::uint64_t loadBe64(const std::uint8_t* p) noexcept {
  return (static_cast<std::uint64_t>(proto::loadBe32(p)) << 32) | proto::loadBe32(p + 4);
}
void storeBe64(std::uint8_t* p, std::uint64_t v) noexcept {
  proto::storeBe32(p, static_cast<std::uint32_t>(v >> 32));
  proto::storeBe32(p + 4, static_cast<std::uint32_t>(v));
}

// Writes the header of a package of `payload` bytes; 0 if it does not fit.
std::size_t header(std::uint8_t* out, std::size_t capacity, PackageType type,
                   std::size_t payload) noexcept {
  const std::size_t size = kHeaderSize + payload;
  if (out == nullptr || size > capacity || size > kMaxPackageSize) return 0;
  proto::storeBe16(out, static_cast<std::uint16_t>(size));
  out[2] = static_cast<std::uint8_t>(type);
  return size;
}

std::size_t withString(std::uint8_t* out, std::size_t capacity, PackageType type,
                       std::size_t prefix, std::string_view text) noexcept {
  const std::size_t size = header(out, capacity, type, prefix + text.size());
  if (size != 0 && !text.empty()) std::memcpy(out + kHeaderSize + prefix, text.data(), text.size());
  return size;
}

}  // namespace

bool isKnownPackageType(std::uint8_t t) noexcept {
  switch (static_cast<PackageType>(t)) {
    case PackageType::kRequestProtocolVersion:
    case PackageType::kGetUrControlVersion:
    case PackageType::kTextMessage:
    case PackageType::kDataPackage:
    case PackageType::kSetupOutputs:
    case PackageType::kSetupInputs:
    case PackageType::kStart:
    case PackageType::kPause:
      return true;
  }
  return false;
}

std::size_t dataTypeSize(DataType t) noexcept { return info(t).size; }
std::string_view dataTypeName(DataType t) noexcept { return info(t).name; }
std::size_t dataTypeCount(DataType t) noexcept { return info(t).count; }

bool parseDataType(std::string_view name, DataType& type) noexcept {
  for (const TypeInfo& i : kTypes) {
    if (i.name == name) {
      type = i.type;
      return true;
    }
  }
  return false;
}

bool Recipe::add(DataType type) noexcept {
  const std::size_t size = dataTypeSize(type);
  if (count >= kMaxFields || kHeaderSize + 1 + data_size + size > kMaxPackageSize) return false;
  types[count] = type;
  offsets[count] = static_cast<std::uint16_t>(data_size);
  data_size += size;
  ++count;
  return true;
}

void Recipe::clear() noexcept {
  count = 0;
  data_size = 0;
}

RecipeStatus parseTypeList(std::string_view types, Recipe& recipe,
                           std::size_t* bad_index) noexcept {
  recipe.clear();
  RecipeStatus status = RecipeStatus::kOk;
  forEachName(types, [&](std::size_t i, std::string_view name) {
    if (status != RecipeStatus::kOk) return;
    DataType t{};
    if (parseDataType(name, t)) {
      if (!recipe.add(t)) status = RecipeStatus::kTooMany;
    } else {
      status = name == kNotFoundName ? RecipeStatus::kNotFound
               : name == kInUseName  ? RecipeStatus::kInUse
                                     : RecipeStatus::kBadType;
    }
    if (status != RecipeStatus::kOk && bad_index != nullptr) *bad_index = i;
  });
  if (status == RecipeStatus::kOk && recipe.count == 0) {
    status = RecipeStatus::kBadType;
    if (bad_index != nullptr) *bad_index = 0;
  }
  return status;
}

// --- Encoders.

std::size_t encodeRequestProtocolVersion(std::uint8_t* out, std::size_t capacity,
                                         std::uint16_t version) noexcept {
  const std::size_t n = header(out, capacity, PackageType::kRequestProtocolVersion, 2);
  if (n != 0) proto::storeBe16(out + kHeaderSize, version);
  return n;
}

std::size_t encodeGetUrControlVersion(std::uint8_t* out, std::size_t capacity) noexcept {
  return header(out, capacity, PackageType::kGetUrControlVersion, 0);
}

std::size_t encodeSetupOutputs(std::uint8_t* out, std::size_t capacity, double frequency_hz,
                               std::string_view names) noexcept {
  if (names.size() > kMaxNamesBytes) return 0;
  const std::size_t n = withString(out, capacity, PackageType::kSetupOutputs, 8, names);
  if (n != 0) storeBeDouble(out + kHeaderSize, frequency_hz);
  return n;
}

std::size_t encodeSetupInputs(std::uint8_t* out, std::size_t capacity,
                              std::string_view names) noexcept {
  if (names.size() > kMaxNamesBytes) return 0;
  return withString(out, capacity, PackageType::kSetupInputs, 0, names);
}

std::size_t encodeStart(std::uint8_t* out, std::size_t capacity) noexcept {
  return header(out, capacity, PackageType::kStart, 0);
}

std::size_t encodePause(std::uint8_t* out, std::size_t capacity) noexcept {
  return header(out, capacity, PackageType::kPause, 0);
}

std::size_t encodeTextMessage(std::uint8_t* out, std::size_t capacity, std::string_view message,
                              std::string_view source, MessageLevel level) noexcept {
  if (message.size() > 255) message = message.substr(0, 255);
  if (source.size() > 255) source = source.substr(0, 255);
  const std::size_t payload = 1 + message.size() + 1 + source.size() + 1;
  const std::size_t n = header(out, capacity, PackageType::kTextMessage, payload);
  if (n == 0) return 0;
  std::uint8_t* p = out + kHeaderSize;
  *p++ = static_cast<std::uint8_t>(message.size());
  if (!message.empty()) std::memcpy(p, message.data(), message.size());
  p += message.size();
  *p++ = static_cast<std::uint8_t>(source.size());
  if (!source.empty()) std::memcpy(p, source.data(), source.size());
  p += source.size();
  *p = static_cast<std::uint8_t>(level);
  return n;
}

std::size_t encodeAcceptReply(std::uint8_t* out, std::size_t capacity, PackageType type,
                              bool accepted) noexcept {
  const std::size_t n = header(out, capacity, type, 1);
  if (n != 0) out[kHeaderSize] = accepted ? 1 : 0;
  return n;
}

std::size_t encodeUrControlVersion(std::uint8_t* out, std::size_t capacity,
                                   const ControllerVersion& v) noexcept {
  const std::size_t n = header(out, capacity, PackageType::kGetUrControlVersion, 16);
  if (n == 0) return 0;
  proto::storeBe32(out + 3, v.major);
  proto::storeBe32(out + 7, v.minor);
  proto::storeBe32(out + 11, v.bugfix);
  proto::storeBe32(out + 15, v.build);
  return n;
}

std::size_t encodeSetupReply(std::uint8_t* out, std::size_t capacity, PackageType type,
                             std::uint8_t recipe_id, std::string_view types) noexcept {
  const std::size_t n = withString(out, capacity, type, 1, types);
  if (n != 0) out[kHeaderSize] = recipe_id;
  return n;
}

// --- Decoders.

bool decodeUint16Payload(const PackageView& p, std::uint16_t& value) noexcept {
  if (p.size != 2 || p.payload == nullptr) return false;
  value = proto::loadBe16(p.payload);
  return true;
}

bool decodeAcceptReply(const PackageView& p, bool& accepted) noexcept {
  if (p.size != 1 || p.payload == nullptr || p.payload[0] > 1) return false;
  accepted = p.payload[0] == 1;
  return true;
}

bool decodeUrControlVersion(const PackageView& p, ControllerVersion& v) noexcept {
  if (p.size != 16 || p.payload == nullptr) return false;
  v.major = proto::loadBe32(p.payload);
  v.minor = proto::loadBe32(p.payload + 4);
  v.bugfix = proto::loadBe32(p.payload + 8);
  v.build = proto::loadBe32(p.payload + 12);
  return true;
}

bool decodeSetupOutputsRequest(const PackageView& p, double& frequency_hz,
                               std::string_view& names) noexcept {
  if (p.size < 8 || p.payload == nullptr) return false;
  frequency_hz = loadBeDouble(p.payload);
  names = std::string_view(reinterpret_cast<const char*>(p.payload + 8), p.size - 8);
  return true;
}

bool decodeSetupReply(const PackageView& p, std::uint8_t& recipe_id,
                      std::string_view& types) noexcept {
  if (p.size < 1 || p.payload == nullptr) return false;
  recipe_id = p.payload[0];
  types = std::string_view(reinterpret_cast<const char*>(p.payload + 1), p.size - 1);
  return true;
}

bool decodeTextMessage(const PackageView& p, std::string_view& message, std::string_view& source,
                       MessageLevel& level) noexcept {
  if (p.payload == nullptr || p.size < 3) return false;
  const std::size_t ml = p.payload[0];
  if (1 + ml + 1 > p.size) return false;
  const std::size_t sl = p.payload[1 + ml];
  if (1 + ml + 1 + sl + 1 != p.size) return false;
  const std::uint8_t lv = p.payload[p.size - 1];
  if (lv > 3) return false;
  message = std::string_view(reinterpret_cast<const char*>(p.payload + 1), ml);
  source = std::string_view(reinterpret_cast<const char*>(p.payload + 2 + ml), sl);
  level = static_cast<MessageLevel>(lv);
  return true;
}

// --- Data packages.

bool DataReader::bind(const Recipe& recipe, const PackageView& package) noexcept {
  if (package.type != static_cast<std::uint8_t>(PackageType::kDataPackage) ||
      package.payload == nullptr || package.size != 1 + recipe.data_size ||
      package.payload[0] != recipe.id) {
    return false;
  }
  recipe_ = &recipe;
  data_ = package.payload + 1;
  return true;
}

double DataReader::getDouble(std::size_t f) const noexcept {
  const std::uint8_t* p = data_ + recipe_->offsets[f];
  switch (recipe_->types[f]) {
    case DataType::kDouble:
    case DataType::kVector3d:
    case DataType::kVector6d:
      return loadBeDouble(p);
    default:
      return static_cast<double>(getInt(f));
  }
}

std::int64_t DataReader::getInt(std::size_t f) const noexcept {
  const std::uint8_t* p = data_ + recipe_->offsets[f];
  switch (recipe_->types[f]) {
    case DataType::kBool:
    case DataType::kUint8:
      return p[0];
    case DataType::kUint32:
    case DataType::kVector6Uint32:
      return static_cast<std::int64_t>(proto::loadBe32(p));
    case DataType::kInt32:
    case DataType::kVector6Int32:
      return static_cast<std::int32_t>(proto::loadBe32(p));
    case DataType::kUint64:
      return static_cast<std::int64_t>(loadBe64(p));
    case DataType::kDouble:
    case DataType::kVector3d:
    case DataType::kVector6d:
      break;
  }
  return 0;
}

std::uint64_t DataReader::getUint64(std::size_t f) const noexcept {
  if (recipe_->types[f] == DataType::kUint64) return loadBe64(data_ + recipe_->offsets[f]);
  return static_cast<std::uint64_t>(getInt(f));
}

void DataReader::getVector(std::size_t f, double* out) const noexcept {
  const std::uint8_t* p = data_ + recipe_->offsets[f];
  const std::size_t n = dataTypeCount(recipe_->types[f]);
  const DataType t = recipe_->types[f];
  for (std::size_t i = 0; i < n; ++i) {
    if (t == DataType::kVector6Int32) {
      out[i] = static_cast<std::int32_t>(proto::loadBe32(p + 4 * i));
    } else if (t == DataType::kVector6Uint32) {
      out[i] = proto::loadBe32(p + 4 * i);
    } else {
      out[i] = loadBeDouble(p + 8 * i);
    }
  }
}

void DataReader::getIntVector(std::size_t f, std::int64_t* out) const noexcept {
  const std::uint8_t* p = data_ + recipe_->offsets[f];
  const DataType t = recipe_->types[f];
  for (std::size_t i = 0; i < 6; ++i) {
    const std::uint32_t raw = proto::loadBe32(p + 4 * i);
    out[i] = t == DataType::kVector6Int32 ? static_cast<std::int32_t>(raw)
                                          : static_cast<std::int64_t>(raw);
  }
}

DataWriter::DataWriter(std::uint8_t* out, std::size_t capacity, const Recipe& recipe) noexcept
    : recipe_(&recipe) {
  if (header(out, capacity, PackageType::kDataPackage, 1 + recipe.data_size) == 0) return;
  out[kHeaderSize] = recipe.id;
  data_ = out + kHeaderSize + 1;
  std::memset(data_, 0, recipe.data_size);
  ok_ = true;
}

void DataWriter::setDouble(std::size_t f, double v) noexcept {
  if (!ok_ || f >= recipe_->count) return;
  const DataType t = recipe_->types[f];
  if (t == DataType::kDouble) {
    storeBeDouble(data_ + recipe_->offsets[f], v);
  } else if (t != DataType::kVector3d && t != DataType::kVector6d && std::isfinite(v)) {
    setInt(f, static_cast<std::int64_t>(std::llround(v)));
  }
}

void DataWriter::setInt(std::size_t f, std::int64_t v) noexcept {
  if (!ok_ || f >= recipe_->count) return;
  std::uint8_t* p = data_ + recipe_->offsets[f];
  switch (recipe_->types[f]) {
    case DataType::kBool:
      p[0] = v != 0 ? 1 : 0;
      break;
    case DataType::kUint8:
      p[0] = static_cast<std::uint8_t>(v);
      break;
    case DataType::kUint32:
    case DataType::kInt32:
      proto::storeBe32(p, static_cast<std::uint32_t>(v));
      break;
    case DataType::kUint64:
      storeBe64(p, static_cast<std::uint64_t>(v));
      break;
    case DataType::kDouble:
      storeBeDouble(p, static_cast<double>(v));
      break;
    default:
      break;
  }
}

void DataWriter::setUint64(std::size_t f, std::uint64_t v) noexcept {
  if (!ok_ || f >= recipe_->count) return;
  if (recipe_->types[f] == DataType::kUint64) {
    storeBe64(data_ + recipe_->offsets[f], v);
  } else {
    setInt(f, static_cast<std::int64_t>(v));
  }
}

void DataWriter::setVector(std::size_t f, const double* v) noexcept {
  if (!ok_ || f >= recipe_->count) return;
  const DataType t = recipe_->types[f];
  if (t != DataType::kVector3d && t != DataType::kVector6d) return;
  std::uint8_t* p = data_ + recipe_->offsets[f];
  for (std::size_t i = 0; i < dataTypeCount(t); ++i) storeBeDouble(p + 8 * i, v[i]);
}

void DataWriter::setIntVector(std::size_t f, const std::int64_t* v) noexcept {
  if (!ok_ || f >= recipe_->count) return;
  const DataType t = recipe_->types[f];
  if (t != DataType::kVector6Int32 && t != DataType::kVector6Uint32) return;
  std::uint8_t* p = data_ + recipe_->offsets[f];
  for (std::size_t i = 0; i < 6; ++i) proto::storeBe32(p + 4 * i, static_cast<std::uint32_t>(v[i]));
}

// --- Framing.

void Framer::reset() noexcept {
  head_ = tail_ = 0;
  broken_ = false;
}

void Framer::compact() noexcept {
  if (head_ == 0) return;
  const std::size_t n = tail_ - head_;
  if (n != 0) std::memmove(buf_.data(), buf_.data() + head_, n);
  head_ = 0;
  tail_ = n;
}

std::size_t Framer::push(const std::uint8_t* data, std::size_t n) noexcept {
  compact();
  const std::size_t room = buf_.size() - tail_;
  const std::size_t k = n < room ? n : room;
  if (k != 0) std::memcpy(buf_.data() + tail_, data, k);
  tail_ += k;
  return k;
}

std::uint8_t* Framer::writePtr() noexcept {
  compact();
  return buf_.data() + tail_;
}

std::size_t Framer::writable() noexcept {
  compact();
  return buf_.size() - tail_;
}

void Framer::commit(std::size_t n) noexcept {
  const std::size_t room = buf_.size() - tail_;
  tail_ += n < room ? n : room;
}

bool Framer::next(PackageView& package) noexcept {
  if (broken_) return false;
  if (tail_ - head_ < kHeaderSize) return false;
  const std::uint8_t* p = buf_.data() + head_;
  const std::size_t size = proto::loadBe16(p);
  if (size < kHeaderSize || size > kMaxPackageSize || !isKnownPackageType(p[2])) {
    ++counters_.bad_headers;
    broken_ = true;
    head_ = tail_ = 0;
    return false;
  }
  if (tail_ - head_ < size) return false;
  package.type = p[2];
  package.payload = p + kHeaderSize;
  package.size = size - kHeaderSize;
  head_ += size;
  ++counters_.packages;
  return true;
}

}  // namespace petmoco::ur::rtde
