// SPDX-License-Identifier: MIT
// A tiny C3D writer for tests: Intel, DEC or MIPS; integer or float points; optional analog words.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace petmoco::test {

enum class Proc : std::uint8_t { kIntel = 84, kDec = 85, kMips = 86 };

struct C3dSpec {
  Proc proc = Proc::kIntel;
  bool float_data = true;
  double scale = 0.1;  // |POINT:SCALE|; written negative for float data
  double rate = 100.0;
  int first_frame = 1;
  std::vector<std::string> labels;
  int label_count = -1;  // POINT:LABELS entries written (-1: all labels)
  int analog_words = 0;  // analog words per frame (written as zeros)
  std::string units = "mm";
  /// If finite, POINT:FRAMES is written as this float instead of the int16 frame count.
  double point_frames_float = std::nan("");
  // frames x markers x (x, y, z, residual); residual < 0 marks a gap.
  std::vector<std::vector<std::array<double, 4>>> frames;
};

class ByteWriter {
 public:
  explicit ByteWriter(Proc p) : proc_(p) {}
  std::vector<std::uint8_t> bytes;
  void u8(int v) { bytes.push_back(static_cast<std::uint8_t>(v & 0xFF)); }
  void i16(int v) {
    const auto u = static_cast<std::uint16_t>(static_cast<std::int16_t>(v));
    if (proc_ == Proc::kMips) {
      u8(u >> 8);
      u8(u & 0xFF);
    } else {
      u8(u & 0xFF);
      u8(u >> 8);
    }
  }
  void f32(double value) {
    const float f = static_cast<float>(value);
    std::uint32_t bits = 0;
    std::memcpy(&bits, &f, sizeof bits);
    if (proc_ == Proc::kMips) {
      u8(static_cast<int>(bits >> 24));
      u8(static_cast<int>(bits >> 16));
      u8(static_cast<int>(bits >> 8));
      u8(static_cast<int>(bits));
    } else if (proc_ == Proc::kIntel) {
      u8(static_cast<int>(bits));
      u8(static_cast<int>(bits >> 8));
      u8(static_cast<int>(bits >> 16));
      u8(static_cast<int>(bits >> 24));
    } else {
      // VAX F: same sign/fraction fields, exponent bias 128 with a 0.1f mantissa (IEEE e + 2),
      // stored as two little-endian 16-bit words, high word first.
      std::uint32_t dec = 0;
      if (f != 0.0F) {
        const std::uint32_t sign = bits & 0x80000000u;
        const std::uint32_t exp = ((bits >> 23) & 0xFFu) + 2u;
        dec = sign | (exp << 23) | (bits & 0x7FFFFFu);
      }
      const std::uint32_t hi = dec >> 16;
      const std::uint32_t lo = dec & 0xFFFFu;
      u8(static_cast<int>(hi & 0xFF));
      u8(static_cast<int>(hi >> 8));
      u8(static_cast<int>(lo & 0xFF));
      u8(static_cast<int>(lo >> 8));
    }
  }
  void chars(const std::string& s) {
    for (const char c : s) {
      u8(c);
    }
  }
  void padTo(std::size_t n) {
    while (bytes.size() < n) {
      u8(0);
    }
  }
  void put16(std::size_t at, int v) {
    ByteWriter w(proc_);
    w.i16(v);
    bytes[at] = w.bytes[0];
    bytes[at + 1] = w.bytes[1];
  }

 private:
  Proc proc_;
};

// Parameter section: groups POINT (1) and ANALOG (2).
inline std::vector<std::uint8_t> parameterEntries(const C3dSpec& s, int data_block) {
  ByteWriter w(s.proc);
  auto group = [&](const std::string& name, int id) {
    w.u8(static_cast<int>(name.size()));
    w.u8(-id);
    w.chars(name);
    w.i16(3);  // offset to next: 2 (this field) + 1 (description length)
    w.u8(0);
  };
  // A parameter: name, group id, type, dims, payload writer.
  auto param = [&](const std::string& name, int id, int type, const std::vector<int>& dims,
                   const std::vector<std::uint8_t>& payload) {
    w.u8(static_cast<int>(name.size()));
    w.u8(id);
    w.chars(name);
    const int next =
        2 + 1 + 1 + static_cast<int>(dims.size()) + static_cast<int>(payload.size()) + 1;
    w.i16(next);
    w.u8(type);
    w.u8(static_cast<int>(dims.size()));
    for (const int d : dims) {
      w.u8(d);
    }
    w.bytes.insert(w.bytes.end(), payload.begin(), payload.end());
    w.u8(0);  // description length
  };
  auto i16payload = [&](int v) {
    ByteWriter p(s.proc);
    p.i16(v);
    return p.bytes;
  };
  auto f32payload = [&](double v) {
    ByteWriter p(s.proc);
    p.f32(v);
    return p.bytes;
  };
  group("POINT", 1);
  group("ANALOG", 2);
  param("USED", 1, 2, {}, i16payload(static_cast<int>(s.labels.size())));
  param("SCALE", 1, 4, {}, f32payload(s.float_data ? -s.scale : s.scale));
  param("RATE", 1, 4, {}, f32payload(s.rate));
  param("DATA_START", 1, 2, {}, i16payload(data_block));
  if (std::isfinite(s.point_frames_float)) {
    param("FRAMES", 1, 4, {}, f32payload(s.point_frames_float));
  } else {
    param("FRAMES", 1, 2, {}, i16payload(static_cast<int>(s.frames.size())));
  }
  const int n_labels = s.label_count < 0 ? static_cast<int>(s.labels.size()) : s.label_count;
  std::vector<std::uint8_t> lab;
  for (int i = 0; i < n_labels; ++i) {
    std::string l = s.labels[static_cast<std::size_t>(i)];
    l.resize(8, ' ');
    lab.insert(lab.end(), l.begin(), l.end());
  }
  param("LABELS", 1, -1, {8, n_labels}, lab);
  param("UNITS", 1, -1, {static_cast<int>(s.units.size())},
        std::vector<std::uint8_t>(s.units.begin(), s.units.end()));
  param("USED", 2, 2, {}, i16payload(s.analog_words));
  // Terminator: a zero-length name ends the list.
  w.u8(0);
  w.u8(0);
  return w.bytes;
}

inline std::vector<std::uint8_t> buildC3d(const C3dSpec& s) {
  const int param_block = 2;
  const int param_blocks = 1;
  const int data_block = param_block + param_blocks;
  ByteWriter w(s.proc);
  // Header block.
  w.u8(param_block);
  w.u8(0x50);
  w.i16(static_cast<int>(s.labels.size()));
  w.i16(s.analog_words);
  w.i16(s.first_frame);
  w.i16(s.first_frame + static_cast<int>(s.frames.size()) - 1);
  w.i16(0);  // max interpolation gap
  w.f32(s.float_data ? -s.scale : s.scale);
  w.i16(data_block);
  w.i16(s.analog_words);  // analog samples per frame (one channel here)
  w.f32(s.rate);
  w.padTo(512);
  // Parameter section.
  w.u8(1);
  w.u8(0x50);
  w.u8(param_blocks);
  w.u8(static_cast<int>(s.proc));
  const std::vector<std::uint8_t> entries = parameterEntries(s, data_block);
  w.bytes.insert(w.bytes.end(), entries.begin(), entries.end());
  w.padTo(static_cast<std::size_t>(data_block - 1) * 512);
  // Data.
  for (const auto& frame : s.frames) {
    for (const auto& p : frame) {
      for (int k = 0; k < 4; ++k) {
        if (s.float_data) {
          w.f32(p[static_cast<std::size_t>(k)]);
        } else if (k < 3) {
          w.i16(static_cast<int>(std::lround(p[static_cast<std::size_t>(k)] / s.scale)));
        } else {
          w.i16(static_cast<int>(p[3]));
        }
      }
    }
    for (int a = 0; a < s.analog_words; ++a) {
      if (s.float_data) {
        w.f32(1234.0);
      } else {
        w.i16(1234);
      }
    }
  }
  w.padTo((w.bytes.size() + 511) / 512 * 512);
  return w.bytes;
}

inline void writeFile(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

}  // namespace petmoco::test
