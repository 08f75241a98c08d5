// SPDX-License-Identifier: MIT
// InProcessRtdeStream: the RTDE client's bytes to an RtdeSession and back, without sockets.
#include "petmoco/ursim/rtde_in_process.hpp"

#include <cstring>

namespace petmoco::ursim {

InProcessRtdeStream::InProcessRtdeStream(UrController& controller, RtdeInputOwnership* ownership)
    : controller_(controller), session_(controller, ownership) {
  readable_.reserve(8192);
}

long InProcessRtdeStream::read(std::uint8_t* buf, std::size_t capacity,
                               std::chrono::microseconds /*timeout*/) noexcept {
  if (!open_) return -1;
  if (!manual_) {
    std::vector<std::uint8_t>& out = session_.output();
    if (controller_.cycles() != seen_cycles_) {
      seen_cycles_ = controller_.cycles();
      session_.onCycle();
    }
    if (!out.empty()) {
      // Compact, then append (capacity is kept: no allocation once warmed up).
      if (read_pos_ > 0) {
        readable_.erase(readable_.begin(), readable_.begin() + static_cast<long>(read_pos_));
        read_pos_ = 0;
      }
      readable_.insert(readable_.end(), out.begin(), out.end());
      out.clear();
    }
  }
  const std::size_t avail = readable_.size() - read_pos_;
  if (avail == 0) return 0;
  const std::size_t n = avail < capacity ? avail : capacity;
  std::memcpy(buf, readable_.data() + read_pos_, n);
  read_pos_ += n;
  if (read_pos_ == readable_.size()) {
    readable_.clear();
    read_pos_ = 0;
  }
  return static_cast<long>(n);
}

bool InProcessRtdeStream::write(const std::uint8_t* data, std::size_t n) noexcept {
  if (!open_) return false;
  try {
    session_.receive(data, n, arrival_s_);
  } catch (...) {
    return false;
  }
  if (session_.broken()) open_ = false;
  // What the session queued while handling these bytes are its replies: they are readable at
  // once (data packages are queued only by onCycle()).
  std::vector<std::uint8_t>& out = session_.output();
  if (!out.empty()) {
    if (read_pos_ > 0) {
      readable_.erase(readable_.begin(), readable_.begin() + static_cast<long>(read_pos_));
      read_pos_ = 0;
    }
    readable_.insert(readable_.end(), out.begin(), out.end());
    out.clear();
  }
  return open_;
}

std::vector<std::uint8_t> InProcessRtdeStream::captureCycle() {
  session_.onCycle();
  std::vector<std::uint8_t> bytes;
  bytes.swap(session_.output());
  return bytes;
}

void InProcessRtdeStream::deliver(const std::uint8_t* data, std::size_t n) {
  if (read_pos_ > 0) {
    readable_.erase(readable_.begin(), readable_.begin() + static_cast<long>(read_pos_));
    read_pos_ = 0;
  }
  readable_.insert(readable_.end(), data, data + n);
}

void submitProgram(UrController& controller, std::string_view text) {
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t nl = text.find('\n', start);
    if (nl == std::string_view::npos) nl = text.size();
    controller.submitScript(text.substr(start, nl - start));
    start = nl + 1;
  }
}

}  // namespace petmoco::ursim
