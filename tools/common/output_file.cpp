// SPDX-License-Identifier: MIT
// OutputFile: checked writes and close (see output_file.hpp).
#include "output_file.hpp"

#include <cerrno>
#include <cstring>
#include <utility>

#include "petmoco/error.hpp"

namespace petmoco::tools {

OutputFile::OutputFile(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) {
    throw Error("cannot write " + path + ": " + std::strerror(errno));
  }
}

OutputFile::~OutputFile() {
  if (file_ != nullptr) std::fclose(file_);
}

OutputFile::OutputFile(OutputFile&& other) noexcept
    : file_(std::exchange(other.file_, nullptr)), path_(std::move(other.path_)) {}

OutputFile& OutputFile::operator=(OutputFile&& other) noexcept {
  if (this != &other) {
    if (file_ != nullptr) std::fclose(file_);
    file_ = std::exchange(other.file_, nullptr);
    path_ = std::move(other.path_);
  }
  return *this;
}

void OutputFile::fail(const char* what, int error) {
  throw Error(std::string(what) + " " + path_ +
              " failed: " + (error != 0 ? std::strerror(error) : "write error"));
}

void OutputFile::printf(const char* format, ...) {
  if (file_ == nullptr) fail("writing", EBADF);
  va_list args;
  va_start(args, format);
  errno = 0;
  const int n = std::vfprintf(file_, format, args);
  va_end(args);
  if (n < 0 || std::ferror(file_) != 0) fail("writing", errno);
}

void OutputFile::write(const void* data, std::size_t n) {
  if (file_ == nullptr) fail("writing", EBADF);
  errno = 0;
  if (std::fwrite(data, 1, n, file_) != n || std::ferror(file_) != 0) fail("writing", errno);
}

void OutputFile::flush() {
  if (file_ == nullptr) fail("writing", EBADF);
  errno = 0;
  if (std::fflush(file_) != 0 || std::ferror(file_) != 0) fail("writing", errno);
}

void OutputFile::close() {
  if (file_ == nullptr) return;
  errno = 0;
  const bool flushed = std::fflush(file_) == 0 && std::ferror(file_) == 0;
  const int flush_error = errno;
  const int closed = std::fclose(file_);
  const int close_error = errno;
  file_ = nullptr;
  if (!flushed) fail("writing", flush_error);
  if (closed != 0) fail("closing", close_error);
}

}  // namespace petmoco::tools
