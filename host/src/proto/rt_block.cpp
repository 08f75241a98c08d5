// SPDX-License-Identifier: MIT
// Real-time block layouts (Rev 7 4+6N, petmoco 60 quadlets, Rev 7 write block).
#include "petmoco/proto/rt_block.hpp"

namespace petmoco::proto {

namespace {

bool validChannels(int n) noexcept { return n >= 1 && n <= kMaxChannels; }

// Reads the Rev 7 part of a block; sizes are checked by the caller.
void readRev7(const std::uint8_t* in, int n, FeedbackRaw& out) noexcept {
  out.timestamp = loadBe32(in);
  out.status = loadBe32(in + 4);
  out.digital_in = loadBe32(in + 8);
  out.temperature = loadBe32(in + 12);
  out.num_channels = n;
  for (int ch = 0; ch < n; ++ch) {
    ChannelRaw& c = out.channel[static_cast<std::size_t>(ch)];
    c.adc = loadBe32(in + 4 * adcOffset(n, ch));
    c.position = loadBe32(in + 4 * positionOffset(n, ch));
    c.period = loadBe32(in + 4 * periodOffset(n, ch));
    c.qtr1 = loadBe32(in + 4 * qtr1Offset(n, ch));
    c.qtr5 = loadBe32(in + 4 * qtr5Offset(n, ch));
    c.run = loadBe32(in + 4 * runOffset(n, ch));
    c.index_latch = 0;
  }
  for (int ch = n; ch < kMaxChannels; ++ch)
    out.channel[static_cast<std::size_t>(ch)] = ChannelRaw{};
}

void writeRev7(std::uint8_t* out, const FeedbackRaw& in, int n) noexcept {
  storeBe32(out, in.timestamp);
  storeBe32(out + 4, in.status);
  storeBe32(out + 8, in.digital_in);
  storeBe32(out + 12, in.temperature);
  for (int ch = 0; ch < n; ++ch) {
    const ChannelRaw& c = in.channel[static_cast<std::size_t>(ch)];
    storeBe32(out + 4 * adcOffset(n, ch), c.adc);
    storeBe32(out + 4 * positionOffset(n, ch), c.position);
    storeBe32(out + 4 * periodOffset(n, ch), c.period);
    storeBe32(out + 4 * qtr1Offset(n, ch), c.qtr1);
    storeBe32(out + 4 * qtr5Offset(n, ch), c.qtr5);
    storeBe32(out + 4 * runOffset(n, ch), c.run);
  }
}

CodecError checkSize(std::size_t size, std::size_t expected) noexcept {
  if (size < expected) return CodecError::kTooShort;
  if (size != expected) return CodecError::kBadLength;
  return CodecError::kOk;
}

}  // namespace

CodecError decodeRev7Block(const std::uint8_t* in, std::size_t size, int num_channels,
                           FeedbackRaw& out) noexcept {
  if (!validChannels(num_channels)) return CodecError::kBadArgument;
  if (in == nullptr) return CodecError::kTooShort;
  const CodecError e = checkSize(size, 4 * rev7BlockQuadlets(num_channels));
  if (e != CodecError::kOk) return e;
  readRev7(in, num_channels, out);
  out.has_index_latch = false;
  return CodecError::kOk;
}

CodecError decodePetmocoBlock(const std::uint8_t* in, std::size_t size, FeedbackRaw& out) noexcept {
  if (in == nullptr) return CodecError::kTooShort;
  const CodecError e = checkSize(size, kPetmocoBlockBytes);
  if (e != CodecError::kOk) return e;
  readRev7(in, kNumEncoders, out);
  for (int ch = 0; ch < kNumEncoders; ++ch) {
    out.channel[static_cast<std::size_t>(ch)].index_latch = loadBe32(in + 4 * indexLatchOffset(ch));
  }
  out.has_index_latch = true;
  return CodecError::kOk;
}

EncodeResult encodeRev7Block(std::uint8_t* out, std::size_t capacity, const FeedbackRaw& in,
                             int num_channels) noexcept {
  if (!validChannels(num_channels)) return {CodecError::kBadArgument, 0};
  const std::size_t size = 4 * rev7BlockQuadlets(num_channels);
  if (capacity < size) return {CodecError::kBufferTooSmall, 0};
  writeRev7(out, in, num_channels);
  return {CodecError::kOk, size};
}

EncodeResult encodePetmocoBlock(std::uint8_t* out, std::size_t capacity,
                                const FeedbackRaw& in) noexcept {
  if (capacity < kPetmocoBlockBytes) return {CodecError::kBufferTooSmall, 0};
  writeRev7(out, in, kNumEncoders);
  for (int ch = 0; ch < kNumEncoders; ++ch) {
    storeBe32(out + 4 * indexLatchOffset(ch), in.channel[static_cast<std::size_t>(ch)].index_latch);
  }
  return {CodecError::kOk, kPetmocoBlockBytes};
}

CodecError decodeRev7WriteBlock(const std::uint8_t* in, std::size_t size, int num_channels,
                                WriteBlockRaw& out) noexcept {
  if (!validChannels(num_channels)) return CodecError::kBadArgument;
  if (in == nullptr) return CodecError::kTooShort;
  const CodecError e = checkSize(size, 4 * rev7WriteBlockQuadlets(num_channels));
  if (e != CodecError::kOk) return e;
  out = WriteBlockRaw{};
  out.num_channels = num_channels;
  for (int ch = 0; ch < num_channels; ++ch) {
    out.dac[static_cast<std::size_t>(ch)] = loadBe32(in + 4 * static_cast<std::size_t>(ch));
  }
  out.control = loadBe32(in + 4 * static_cast<std::size_t>(num_channels));
  return CodecError::kOk;
}

EncodeResult encodeRev7WriteBlock(std::uint8_t* out, std::size_t capacity,
                                  const WriteBlockRaw& in) noexcept {
  if (!validChannels(in.num_channels)) return {CodecError::kBadArgument, 0};
  const std::size_t size = 4 * rev7WriteBlockQuadlets(in.num_channels);
  if (capacity < size) return {CodecError::kBufferTooSmall, 0};
  for (int ch = 0; ch < in.num_channels; ++ch) {
    storeBe32(out + 4 * static_cast<std::size_t>(ch), in.dac[static_cast<std::size_t>(ch)]);
  }
  storeBe32(out + 4 * static_cast<std::size_t>(in.num_channels), in.control);
  return {CodecError::kOk, size};
}

}  // namespace petmoco::proto
