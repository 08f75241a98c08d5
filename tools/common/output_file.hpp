// SPDX-License-Identifier: MIT
// A file written by a tool whose every write and the final close are checked.
#pragma once

#include <cstdarg>
#include <cstddef>
#include <cstdio>
#include <string>

namespace petmoco::tools {

/// A stdio file opened for writing. Every write and close() throw petmoco::Error naming the path
/// and the system's reason when they fail; the destructor closes silently (a path that did not
/// reach close() already failed).
class OutputFile {
 public:
  OutputFile() = default;
  /// Opens (truncates) `path`. @throws petmoco::Error if it cannot be opened for writing.
  explicit OutputFile(const std::string& path);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  OutputFile(OutputFile&& other) noexcept;
  OutputFile& operator=(OutputFile&& other) noexcept;

  bool isOpen() const noexcept { return file_ != nullptr; }
  const std::string& path() const noexcept { return path_; }
  std::FILE* get() const noexcept { return file_; }

  /// printf into the file. @throws petmoco::Error on a write error.
  void printf(const char* format, ...) __attribute__((format(printf, 2, 3)));
  /// Writes n bytes. @throws petmoco::Error on a write error.
  void write(const void* data, std::size_t n);
  /// fflush. @throws petmoco::Error on a write error.
  void flush();
  /// Flushes and closes. @throws petmoco::Error if a write or the close failed.
  void close();

 private:
  [[noreturn]] void fail(const char* what, int error);
  std::FILE* file_ = nullptr;
  std::string path_;
};

}  // namespace petmoco::tools
