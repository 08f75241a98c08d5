// SPDX-License-Identifier: MIT
// C3D reader: header, parameter section and 3D point data for Intel, DEC and MIPS files.
//
// Layout (c3d.org "The C3D File Format User Guide"): 512-byte blocks. Block 1 is the header:
//   byte 0 parameter-section block (1-based), byte 1 key 0x50, word 2 point count, word 3 analog
//   words per frame, words 4/5 first/last frame, float at 12 POINT:SCALE, word 9 data block,
//   float at 20 frame rate (words counted from 1, 16 bits each).
// The parameter section starts with 4 bytes (byte 3: processor type 84 Intel, 85 DEC, 86 MIPS),
// then groups (id < 0) and parameters (id > 0): int8 name length, int8 id, name, int16 offset to
// the next entry (from the offset field), then for parameters int8 type (-1 char, 1 byte, 2 int16,
// 4 float), uint8 dimension count, dimensions, data, then a description.
// Data: per frame, per point x, y, z, residual word (int16 if POINT:SCALE > 0, else float), then
// the analog words. Intel: little-endian IEEE; DEC: little-endian words, VAX F floats; MIPS:
// big-endian IEEE.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "petmoco/error.hpp"
#include "petmoco/motion/markers.hpp"
#include "petmoco/numeric.hpp"

namespace petmoco::motion {
namespace {

constexpr std::size_t kBlock = 512;
/// Largest frame count accepted (a day at 1 kHz); the file size bounds it further.
constexpr std::size_t kMaxFrames = 100'000'000;
/// Largest marker coordinate accepted (mm), as for the text readers.
constexpr double kMaxCoordinateMm = 1e7;

enum class Processor { kIntel = 84, kDec = 85, kMips = 86 };

struct Param {
  int group_id = 0;
  int type = 0;
  std::vector<int> dims;
  std::size_t data = 0;  // offset of the data in the file
  std::size_t bytes = 0;
};

class C3dFile {
 public:
  C3dFile(std::string path, std::vector<std::uint8_t> bytes)
      : path_(std::move(path)), bytes_(std::move(bytes)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& why) const {
    throw ConfigError(path_ + ": C3D " + field + ": " + why);
  }

  std::size_t size() const { return bytes_.size(); }
  std::uint8_t u8(std::size_t at) const { return bytes_[at]; }
  /// A signed byte (two's complement), as a number.
  int i8(std::size_t at) const {
    const int b = bytes_[at];
    return b < 128 ? b : b - 256;
  }

  std::uint16_t u16(std::size_t at) const {
    const unsigned a = bytes_[at];
    const unsigned b = bytes_[at + 1];
    return static_cast<std::uint16_t>(proc_ == Processor::kMips ? (a << 8) | b : a | (b << 8));
  }
  std::int16_t i16(std::size_t at) const { return static_cast<std::int16_t>(u16(at)); }

  double f32(std::size_t at) const {
    const std::uint32_t b0 = bytes_[at];
    const std::uint32_t b1 = bytes_[at + 1];
    const std::uint32_t b2 = bytes_[at + 2];
    const std::uint32_t b3 = bytes_[at + 3];
    std::uint32_t bits = 0;
    switch (proc_) {
      case Processor::kIntel:
        bits = b0 | (b1 << 8) | (b2 << 16) | (b3 << 24);
        break;
      case Processor::kMips:
        bits = (b0 << 24) | (b1 << 16) | (b2 << 8) | b3;
        break;
      case Processor::kDec: {
        // VAX F_floating: word 0 (little-endian) holds sign, 8-bit exponent (bias 128) and the top
        // 7 fraction bits, word 1 the low 16. Mantissa 0.1f, so as an IEEE pattern the value is 4x.
        const std::uint32_t w0 = b0 | (b1 << 8);
        const std::uint32_t w1 = b2 | (b3 << 8);
        bits = (w0 << 16) | w1;
        if (((bits >> 23) & 0xFFu) == 0) {
          return 0.0;  // exponent 0: zero (or a reserved operand, read as zero)
        }
        float f = 0.0F;
        std::memcpy(&f, &bits, sizeof f);
        return static_cast<double>(f) / 4.0;
      }
    }
    float f = 0.0F;
    std::memcpy(&f, &bits, sizeof f);
    return static_cast<double>(f);
  }

  void setProcessor(Processor p) { proc_ = p; }

  const std::string& path() const { return path_; }

  void parseParameters(std::size_t start, std::size_t end) {
    std::map<int, std::string> groups;
    std::vector<std::pair<std::string, Param>> params;  // name, param (group resolved later)
    std::size_t pos = start;
    for (int entry = 0; entry < 100000; ++entry) {
      if (pos + 2 > end) {
        break;  // the last entry's offset may point at or past the section end: the list ends
      }
      const int name_len = std::abs(static_cast<int>(i8(pos)));
      const int id = i8(pos + 1);
      if (name_len == 0 || id == 0) {
        break;
      }
      const std::size_t offset_at = pos + 2 + static_cast<std::size_t>(name_len);
      if (offset_at + 2 > end) {
        fail("parameter section", "entry " + std::to_string(entry) + " name runs past the end");
      }
      const std::string name(reinterpret_cast<const char*>(&bytes_[pos + 2]),
                             static_cast<std::size_t>(name_len));
      const int next = u16(offset_at);
      const std::size_t body = offset_at + 2;
      if (id < 0) {
        groups[-id] = upper(name);
      } else {
        if (body + 2 > end) {
          fail("parameter " + name, "header runs past the parameter section");
        }
        Param p;
        p.group_id = id;
        p.type = i8(body);
        const int ndims = u8(body + 1);
        if (p.type != -1 && p.type != 1 && p.type != 2 && p.type != 4) {
          fail("parameter " + name, "data type " + std::to_string(p.type) +
                                        " is not -1 (char), 1 (byte), 2 (int16) or 4 (float)");
        }
        if (body + 2 + static_cast<std::size_t>(ndims) > end) {
          fail("parameter " + name, "dimensions run past the parameter section");
        }
        std::size_t count = 1;
        for (int d = 0; d < ndims; ++d) {
          p.dims.push_back(u8(body + 2 + static_cast<std::size_t>(d)));
          count *= static_cast<std::size_t>(p.dims.back());
        }
        p.data = body + 2 + static_cast<std::size_t>(ndims);
        p.bytes = count * static_cast<std::size_t>(std::abs(p.type));
        if (p.data + p.bytes > end) {
          fail("parameter " + name,
               "data (" + std::to_string(p.bytes) + " bytes) runs past the parameter section");
        }
        params.emplace_back(upper(name), p);
      }
      if (next == 0) {
        break;
      }
      pos = offset_at + static_cast<std::size_t>(next);
    }
    for (const auto& [name, p] : params) {
      const auto g = groups.find(p.group_id);
      const std::string group = g == groups.end() ? "?" + std::to_string(p.group_id) : g->second;
      params_[group + ":" + name] = p;
    }
  }

  const Param* param(const std::string& key) const {
    const auto it = params_.find(key);
    return it == params_.end() ? nullptr : &it->second;
  }

  // A scalar parameter as a number (first element), whatever its numeric type.
  bool number(const std::string& key, double& out) const {
    const Param* p = param(key);
    if (p == nullptr || p->bytes == 0) {
      return false;
    }
    switch (p->type) {
      case 1:
        out = u8(p->data);
        return true;
      case 2:
        out = i16(p->data);
        return true;
      case 4:
        out = f32(p->data);
        return true;
      default:
        return false;
    }
  }

  // A character parameter as strings (dims[0] characters each, dims[1] of them), blanks trimmed.
  std::vector<std::string> strings(const std::string& key) const {
    std::vector<std::string> out;
    const Param* p = param(key);
    if (p == nullptr) {
      return out;
    }
    if (p->type != -1) {
      fail(key, "is not a character parameter (type " + std::to_string(p->type) + ")");
    }
    if (p->dims.empty()) {
      out.push_back(trim(std::string(reinterpret_cast<const char*>(&bytes_[p->data]), p->bytes)));
      return out;
    }
    const std::size_t len = static_cast<std::size_t>(p->dims[0]);
    const std::size_t n = len == 0 ? 0 : p->bytes / len;
    for (std::size_t i = 0; i < n; ++i) {
      out.push_back(
          trim(std::string(reinterpret_cast<const char*>(&bytes_[p->data + i * len]), len)));
    }
    return out;
  }

  static std::string upper(std::string s) {
    for (char& c : s) {
      if (c >= 'a' && c <= 'z') {
        c = static_cast<char>(c - 'a' + 'A');
      }
    }
    return s;
  }
  static std::string trim(const std::string& s) {
    std::size_t end = s.size();
    while (end > 0 && (s[end - 1] == ' ' || s[end - 1] == '\0')) {
      --end;
    }
    std::size_t begin = 0;
    while (begin < end && s[begin] == ' ') {
      ++begin;
    }
    return s.substr(begin, end - begin);
  }

 private:
  std::string path_;
  std::vector<std::uint8_t> bytes_;
  Processor proc_ = Processor::kIntel;
  std::map<std::string, Param> params_;
};

}  // namespace

MarkerData readC3d(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw ConfigError(path + ": cannot open the C3D file");
  }
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
  C3dFile f(path, std::move(bytes));
  if (f.size() < kBlock) {
    f.fail("header",
           "truncated: the header block needs 512 bytes, the file has " + std::to_string(f.size()));
  }
  if (f.u8(1) != 0x50) {
    f.fail("header byte 2 (key)",
           "is " + std::to_string(f.u8(1)) + ", expected 80 (0x50): not a C3D file");
  }
  const std::size_t param_block = f.u8(0);
  if (param_block < 2 || (param_block - 1) * kBlock + 4 > f.size()) {
    f.fail("header byte 1 (parameter section pointer)",
           "block " + std::to_string(param_block) + " is not inside the file (" +
               std::to_string(f.size()) + " bytes, first parameter block is 2 or later)");
  }
  const std::size_t param_start = (param_block - 1) * kBlock;
  const int proc = f.u8(param_start + 3);
  if (proc != 84 && proc != 85 && proc != 86) {
    f.fail("parameter section byte 4 (processor type)",
           "is " + std::to_string(proc) + ", expected 84 (Intel), 85 (DEC) or 86 (MIPS)");
  }
  f.setProcessor(static_cast<Processor>(proc));
  const std::size_t param_blocks = f.u8(param_start + 2);
  std::size_t param_end = param_start + std::max<std::size_t>(param_blocks, 1) * kBlock;
  if (param_end > f.size()) {
    f.fail("parameter section", "truncated: " + std::to_string(param_blocks) +
                                    " blocks from block " + std::to_string(param_block) + " need " +
                                    std::to_string(param_end) + " bytes, the file has " +
                                    std::to_string(f.size()));
  }
  f.parseParameters(param_start + 4, param_end);

  const int header_points = f.u16(2);
  const std::size_t analog_words = f.u16(4);
  const int first_frame = f.u16(6);
  const int last_frame = f.u16(8);
  double scale = f.f32(12);
  std::size_t data_block = f.u16(16);
  double rate = f.f32(20);

  double v = 0.0;
  int points = header_points;
  if (f.number("POINT:USED", v)) {
    // Stored as a signed int16 by some writers: -1 is 65535.
    const double used = v < 0 ? v + 65536.0 : v;
    if (!toIntegral(used, 0, 65535, points)) {
      f.fail("POINT:USED", "is " + std::to_string(v) + ", not a point count 0..65535");
    }
    if (points != header_points) {
      f.fail("POINT:USED", "is " + std::to_string(points) + " but header word 2 says " +
                               std::to_string(header_points));
    }
  }
  if (f.number("POINT:SCALE", v)) {
    scale = v;
  }
  if (f.number("POINT:RATE", v)) {
    rate = v;
  }
  if (f.number("POINT:DATA_START", v) && v != 0) {
    const double start = v < 0 ? v + 65536.0 : v;
    if (!toIntegral(start, std::size_t{1}, std::size_t{65535}, data_block)) {
      f.fail("POINT:DATA_START", "is " + std::to_string(v) + ", not a block number 1..65535");
    }
  }
  if (!std::isfinite(scale) || scale == 0.0) {
    f.fail("POINT:SCALE", "is " + std::to_string(scale) +
                              ", must be non-zero (> 0 integer data, "
                              "< 0 float data)");
  }
  if (!std::isfinite(rate) || rate <= 0.0) {
    f.fail("POINT:RATE", "is " + std::to_string(rate) + ", must be > 0");
  }
  if (last_frame < first_frame) {
    f.fail("header words 4-5 (first/last frame)", "last frame " + std::to_string(last_frame) +
                                                      " is before first frame " +
                                                      std::to_string(first_frame));
  }
  std::size_t frames = static_cast<std::size_t>(last_frame - first_frame + 1);
  if (f.number("POINT:FRAMES", v)) {
    // Files with more than 65535 frames keep the count in POINT:FRAMES (as float or unsigned).
    const double pf = v < 0 ? v + 65536.0 : v;
    if (pf > 65535.0 || (pf > static_cast<double>(frames) && last_frame == 65535)) {
      if (!toIntegral(pf, std::size_t{0}, kMaxFrames, frames)) {
        f.fail("POINT:FRAMES",
               "is " + std::to_string(v) + ", not a frame count 0.." + std::to_string(kMaxFrames));
      }
    }
  }

  std::vector<std::string> labels = f.strings("POINT:LABELS");
  for (int k = 2; k < 100; ++k) {
    const std::vector<std::string> more = f.strings("POINT:LABELS" + std::to_string(k));
    if (more.empty()) {
      break;
    }
    labels.insert(labels.end(), more.begin(), more.end());
  }
  if (labels.size() < static_cast<std::size_t>(points)) {
    f.fail("POINT:LABELS", "holds " + std::to_string(labels.size()) + " labels but POINT:USED is " +
                               std::to_string(points));
  }
  labels.resize(static_cast<std::size_t>(points));

  double unit_scale = 1.0;
  const std::vector<std::string> units = f.strings("POINT:UNITS");
  if (!units.empty() && !units[0].empty()) {
    const std::string& u = units[0];
    if (u == "mm") {
      unit_scale = 1.0;
    } else if (u == "cm") {
      unit_scale = 10.0;
    } else if (u == "m") {
      unit_scale = 1000.0;
    } else {
      f.fail("POINT:UNITS", "'" + u + "' is not mm, cm or m");
    }
  }

  const bool is_float = scale < 0.0;
  const std::size_t word = is_float ? 4 : 2;
  const std::size_t frame_bytes = (4 * static_cast<std::size_t>(points) + analog_words) * word;
  if (data_block < 2) {
    f.fail("POINT:DATA_START / header word 9",
           "data block " + std::to_string(data_block) + " must be 2 or later");
  }
  const std::size_t data_start = (data_block - 1) * kBlock;
  if (data_start < param_start + 4) {
    f.fail("POINT:DATA_START / header word 9",
           "data block " + std::to_string(data_block) + " is inside the parameter section");
  }
  // In floating point first: frames * frame_bytes may not fit a size_t.
  const double need_bytes = static_cast<double>(data_start) +
                            static_cast<double>(frames) * static_cast<double>(frame_bytes);
  const std::size_t need = need_bytes > static_cast<double>(f.size())
                               ? std::numeric_limits<std::size_t>::max()
                               : data_start + frames * frame_bytes;
  if (need > f.size()) {
    f.fail("data section", "truncated: " + std::to_string(frames) + " frames of " +
                               std::to_string(frame_bytes) + " bytes from block " +
                               std::to_string(data_block) + " need " +
                               std::to_string(static_cast<long double>(need_bytes)) +
                               " bytes, the file has " + std::to_string(f.size()));
  }

  MarkerData out;
  out.source = path;
  out.labels = std::move(labels);
  out.rate_hz = rate;
  out.first_frame = first_frame;
  out.frames = frames;
  const std::size_t n = static_cast<std::size_t>(points);
  out.xyz.assign(frames * n, Eigen::Vector3d::Constant(std::nan("")));
  out.valid.assign(frames * n, 0);
  const double coord_scale = (is_float ? 1.0 : scale) * unit_scale;
  for (std::size_t fr = 0; fr < frames; ++fr) {
    const std::size_t base = data_start + fr * frame_bytes;
    for (std::size_t m = 0; m < n; ++m) {
      const std::size_t at = base + m * 4 * word;
      Eigen::Vector3d p;
      double residual = 0.0;
      if (is_float) {
        p = Eigen::Vector3d(f.f32(at), f.f32(at + 4), f.f32(at + 8));
        residual = f.f32(at + 12);
      } else {
        p = Eigen::Vector3d(f.i16(at), f.i16(at + 2), f.i16(at + 4));
        residual = f.i16(at + 6);
      }
      const bool ok = residual >= 0.0 && p.allFinite();
      if (ok && !((p * coord_scale).cwiseAbs().maxCoeff() <= kMaxCoordinateMm)) {
        f.fail("data frame " + std::to_string(first_frame + static_cast<long long>(fr)) +
                   " point " + out.labels[m],
               "a coordinate is beyond +-1e7 mm (no capture volume is that large)");
      }
      if (ok) {
        out.xyz[fr * n + m] = p * coord_scale;
        out.valid[fr * n + m] = 1;
      }
    }
  }
  return out;
}

}  // namespace petmoco::motion
