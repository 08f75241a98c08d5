// SPDX-License-Identifier: MIT
// A scripted in-memory ByteStream for the RTDE client tests: the test answers each package the
// client writes (cut by the test's own framing) and pushes data packages built with the
// reference writer. Its buffers are reserved up front, so read/write do not allocate.
#pragma once

#include <algorithm>
#include <cstring>
#include <functional>
#include <vector>

#include "petmoco/ur/byte_stream.hpp"

namespace petmoco::test {

class FakeRtdeStream final : public ur::ByteStream {
 public:
  using Package = std::vector<std::uint8_t>;
  /// Called for every whole package the client writes; returns the bytes to answer with.
  std::function<Package(const Package&)> responder;

  FakeRtdeStream() {
    to_client_.reserve(1 << 16);
    from_client_.reserve(1 << 16);
    partial_.reserve(1 << 12);
  }

  long read(std::uint8_t* buf, std::size_t capacity,
            std::chrono::microseconds /*timeout*/) noexcept override {
    if (!open_) return -1;
    const std::size_t avail = to_client_.size() - read_pos_;
    if (avail == 0) return 0;
    const std::size_t n = std::min(avail, std::min(capacity, chunk_));
    std::memcpy(buf, to_client_.data() + read_pos_, n);
    read_pos_ += n;
    if (read_pos_ == to_client_.size()) {
      to_client_.clear();
      read_pos_ = 0;
    }
    return static_cast<long>(n);
  }

  bool write(const std::uint8_t* data, std::size_t n) noexcept override {
    if (!open_) return false;
    from_client_.insert(from_client_.end(), data, data + n);
    partial_.insert(partial_.end(), data, data + n);
    while (partial_.size() >= 3) {
      const std::size_t size = (std::size_t{partial_[0]} << 8) | partial_[1];
      if (size < 3 || partial_.size() < size) break;
      ++packages_from_client_;
      if (responder) {
        const Package p(partial_.begin(), partial_.begin() + static_cast<long>(size));
        partial_.erase(partial_.begin(), partial_.begin() + static_cast<long>(size));
        push(responder(p));
      } else {
        partial_.erase(partial_.begin(), partial_.begin() + static_cast<long>(size));
      }
    }
    return true;
  }

  bool isOpen() const noexcept override { return open_; }

  void push(const Package& bytes) {
    to_client_.insert(to_client_.end(), bytes.begin(), bytes.end());
  }
  void close() { open_ = false; }
  /// Largest number of bytes one read() returns (split reads).
  void setChunk(std::size_t n) { chunk_ = n; }
  std::vector<std::uint8_t>& fromClient() { return from_client_; }
  std::size_t packagesFromClient() const { return packages_from_client_; }

 private:
  std::vector<std::uint8_t> to_client_;
  std::size_t read_pos_ = 0;
  std::vector<std::uint8_t> from_client_;
  std::vector<std::uint8_t> partial_;
  std::size_t chunk_ = 1 << 20;
  std::size_t packages_from_client_ = 0;
  bool open_ = true;
};

}  // namespace petmoco::test
