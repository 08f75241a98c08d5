// SPDX-License-Identifier: MIT
// Fuzz target: the dVRK 1394-over-UDP codec (requests, replies, the real-time blocks and the
// feedback decode). Decoders never throw and never read outside the input; a decoded request
// re-encodes to a request that decodes the same.
#include <array>
#include <cstdlib>

#include "fuzz_target.hpp"
#include "petmoco/board/feedback.hpp"
#include "petmoco/proto/packet.hpp"
#include "petmoco/proto/rt_block.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace petmoco;
  proto::Request req;
  if (proto::decodeRequest(data, size, req) == proto::CodecError::kOk) {
    if (req.tcode == proto::Tcode::kQuadRead) {
      std::array<std::uint8_t, proto::kMaxDatagramSize> out{};
      const proto::EncodeResult e = proto::encodeQuadRead(out.data(), out.size(), req.header);
      proto::Request again;
      if (!e || proto::decodeRequest(out.data(), e.size, again) != proto::CodecError::kOk ||
          again.header.address != req.header.address || again.header.tl != req.header.tl ||
          again.header.node != req.header.node) {
        std::abort();
      }
    }
  }
  proto::Reply reply;
  if (proto::decodeReply(data, size, reply) == proto::CodecError::kOk &&
      reply.kind == proto::ReplyKind::kBlock) {
    proto::FeedbackRaw raw;
    proto::decodePetmocoBlock(reply.data, reply.length, raw);
    board::Feedback fb;
    board::decodeFeedback(reply.data, reply.length, board::FeedbackConfig{}, fb);
  }
  // The block decoders straight on the bytes.
  proto::FeedbackRaw raw;
  proto::decodePetmocoBlock(data, size, raw);
  board::Feedback fb;
  board::decodeFeedback(data, size, board::FeedbackConfig{}, fb);
  return 0;
}
