// SPDX-License-Identifier: MIT
// The libFuzzer entry point every fuzz target defines, and a helper for the file readers.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace petmoco::fuzz {

/// A per-process scratch file holding the input (the readers under test read paths). It lives in
/// $TMPDIR (default /tmp) and is rewritten for every input.
inline std::string writeScratch(const std::uint8_t* data, std::size_t size, const char* extension) {
  const char* dir = std::getenv("TMPDIR");
  const std::string path = std::string(dir != nullptr && *dir != '\0' ? dir : "/tmp") +
                           "/petmoco_fuzz_" + std::to_string(::getpid()) + extension;
  if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
    if (size > 0) std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  return path;
}

}  // namespace petmoco::fuzz
