// SPDX-License-Identifier: MIT
// M25P16 pin-level model (see the header for what is modelled and checked).
#include "petmoco/m25p16/m25p16.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace petmoco::m25p16 {
namespace {

constexpr std::uint8_t kOpWren = 0x06, kOpWrdi = 0x04, kOpRdid = 0x9F, kOpRdsr = 0x05,
                       kOpWrsr = 0x01, kOpRead = 0x03, kOpFastRead = 0x0B, kOpPp = 0x02,
                       kOpSe = 0xD8, kOpBe = 0xC7, kOpDp = 0xB9, kOpRes = 0xAB;

}  // namespace

M25p16::M25p16(Timing timing) : timing_(timing), mem_(kSize, 0xFF) {}

void M25p16::load(std::size_t addr, const std::vector<std::uint8_t>& bytes) {
  if (addr > kSize || bytes.size() > kSize - addr) {
    throw std::out_of_range("M25p16::load: past the end of the 2 MiB array");
  }
  std::copy(bytes.begin(), bytes.end(), mem_.begin() + static_cast<std::ptrdiff_t>(addr));
}

std::uint8_t M25p16::statusRegister(std::uint64_t t_ps) const {
  std::uint8_t sr = sr_;
  if (busy(t_ps)) {
    sr |= kSrWip;
  } else if (wel_clear_at_end_) {
    sr &= static_cast<std::uint8_t>(~kSrWel);
  }
  return sr;
}

void M25p16::violation(std::uint64_t t_ps, const std::string& what) {
  std::ostringstream s;
  s << "t=" << t_ps << " ps: " << what;
  violations_.push_back(s.str());
}

bool M25p16::isProtected(std::size_t addr) const {
  // BP2..BP0 protect the upper 1/32, 1/16, ... of the array; 0b111 and 0b110 protect all of it.
  const int bp = (sr_ & kSrBp) >> 2;
  if (bp == 0) return false;
  if (bp >= 6) return true;
  const std::size_t protected_bytes = kSectorSize << (bp - 1);
  return addr >= kSize - protected_bytes;
}

void M25p16::finishCycle(std::uint64_t t_ps) {
  // A program/erase/write-status cycle that has ended clears WEL.
  if (wel_clear_at_end_ && !busy(t_ps)) {
    sr_ &= static_cast<std::uint8_t>(~kSrWel);
    wel_clear_at_end_ = false;
  }
  if (power_down_pending_ && t_ps >= power_change_ps_) {
    deep_power_down_ = true;
    power_down_pending_ = false;
  }
  if (release_pending_ && t_ps >= power_change_ps_) {
    deep_power_down_ = false;
    release_pending_ = false;
  }
}

bool M25p16::step(std::uint64_t t_ps, bool s_n, bool c, bool d) {
  finishCycle(t_ps);
  if (s_n != s_n_) {
    if (!s_n) {
      onSelect(t_ps);
    } else {
      onDeselect(t_ps);
    }
    s_n_ = s_n;
  }
  if (c != c_) {
    if (!s_n_) {
      if (c) {
        onRise(t_ps, d);
      } else {
        onFall(t_ps);
      }
    }
    c_ = c;
  }
  return q_;
}

void M25p16::onSelect(std::uint64_t t_ps) {
  if (ever_selected_ && t_ps - deselect_ps_ < timing_.min_deselect_ps) {
    violation(t_ps, "S low " + std::to_string(t_ps - deselect_ps_) +
                        " ps after S high (tSHSL is 100 ns)");
  }
  ever_selected_ = true;
  op_ = Op::kNone;
  bits_ = 0;
  in_byte_ = 0;
  bytes_.clear();
  page_.clear();
  out_active_ = false;
  busy_at_select_ = busy(t_ps);
  have_rise_ = false;
}

void M25p16::onRise(std::uint64_t t_ps, bool d) {
  if (have_rise_) {
    const std::uint64_t period = t_ps - last_rise_ps_;
    const bool reading = out_active_ && (op_ == Op::kRead);
    const std::uint64_t min =
        reading ? timing_.min_read_clock_period_ps : timing_.min_clock_period_ps;
    if (period < min) {
      violation(t_ps, "C period " + std::to_string(period) + " ps, minimum " + std::to_string(min) +
                          (reading ? " (fR, READ)" : " (fC)"));
    }
  }
  have_rise_ = true;
  last_rise_ps_ = t_ps;

  in_byte_ = static_cast<std::uint8_t>((in_byte_ << 1) | (d ? 1 : 0));
  ++bits_;
  if (bits_ % 8 != 0) return;
  const std::uint8_t b = in_byte_;
  in_byte_ = 0;
  bytes_.push_back(b);
  const std::size_t n = bytes_.size();
  if (n == 1) {
    switch (b) {
      case kOpWren:
        op_ = Op::kWren;
        break;
      case kOpWrdi:
        op_ = Op::kWrdi;
        break;
      case kOpRdid:
        op_ = Op::kRdid;
        break;
      case kOpRdsr:
        op_ = Op::kRdsr;
        break;
      case kOpWrsr:
        op_ = Op::kWrsr;
        break;
      case kOpRead:
        op_ = Op::kRead;
        break;
      case kOpFastRead:
        op_ = Op::kFastRead;
        break;
      case kOpPp:
        op_ = Op::kPp;
        break;
      case kOpSe:
        op_ = Op::kSe;
        break;
      case kOpBe:
        op_ = Op::kBe;
        break;
      case kOpDp:
        op_ = Op::kDp;
        break;
      case kOpRes:
        op_ = Op::kRes;
        break;
      default:
        op_ = Op::kUnknown;
        break;
    }
    // While a cycle is in progress only RDSR is decoded; in deep power-down only RES.
    if (busy_at_select_ && op_ != Op::kRdsr) {
      ++counters_.ignored_busy;
      op_ = Op::kUnknown;
    } else if (deep_power_down_ && op_ != Op::kRes) {
      ++counters_.ignored_power_down;
      op_ = Op::kUnknown;
    }
    if (op_ == Op::kRdsr || op_ == Op::kRdid) {
      id_index_ = 0;
      out_active_ = true;
      out_byte_ = nextOutputByte(t_ps);
      out_bit_ = 7;
    }
    return;
  }
  if ((op_ == Op::kRead && n == 4) || (op_ == Op::kFastRead && n == 5)) {
    read_addr_ = (static_cast<std::uint32_t>(bytes_[1]) << 16 |
                  static_cast<std::uint32_t>(bytes_[2]) << 8 | bytes_[3]) &
                 (kSize - 1);
    out_active_ = true;
    out_byte_ = nextOutputByte(t_ps);
    out_bit_ = 7;
  } else if (op_ == Op::kRes && n == 4) {
    out_active_ = true;
    out_byte_ = kResSignature;
    out_bit_ = 7;
  } else if (op_ == Op::kPp && n > 4) {
    page_.push_back(b);
    if (page_.size() > kPageSize) page_.erase(page_.begin());  // the last 256 bytes are kept
  }
}

std::uint8_t M25p16::nextOutputByte(std::uint64_t t_ps) {
  switch (op_) {
    case Op::kRdsr:
      return statusRegister(t_ps);
    case Op::kRdid: {
      static constexpr std::uint8_t kId[3] = {0x20, 0x20, 0x15};
      const int k = id_index_++;
      return k < 3 ? kId[k] : 0x00;
    }
    case Op::kRead:
    case Op::kFastRead: {
      const std::uint8_t v = mem_[read_addr_];
      read_addr_ = (read_addr_ + 1) & (kSize - 1);  // the whole array, wrapping at its end
      return v;
    }
    case Op::kRes:
      return kResSignature;
    default:
      return 0xFF;
  }
}

void M25p16::onFall(std::uint64_t t_ps) {
  if (!out_active_) return;
  // The first falling edge after the instruction's last bit drives bit 7 of the first byte.
  q_ = ((out_byte_ >> out_bit_) & 1) != 0;
  if (out_bit_ == 0) {
    out_byte_ = nextOutputByte(t_ps);
    out_bit_ = 7;
  } else {
    --out_bit_;
  }
}

void M25p16::onDeselect(std::uint64_t t_ps) {
  deselect_ps_ = t_ps;
  q_ = true;  // high impedance (pulled up)
  out_active_ = false;
  if (bits_ == 0) return;
  ++counters_.instructions;
  const std::size_t n = bytes_.size();
  const bool on_byte = bits_ % 8 == 0;
  auto framing = [&](std::size_t want, bool at_least) {
    const bool ok = on_byte && (at_least ? n >= want : n == want);
    if (!ok) ++counters_.ignored_framing;
    return ok;
  };
  auto needWel = [&]() {
    if ((sr_ & kSrWel) == 0) {
      ++counters_.ignored_no_wel;
      return false;
    }
    return true;
  };
  auto address = [&]() {
    return static_cast<std::size_t>(static_cast<std::uint32_t>(bytes_[1]) << 16 |
                                    static_cast<std::uint32_t>(bytes_[2]) << 8 | bytes_[3]) &
           (kSize - 1);
  };
  auto startCycle = [&](std::uint64_t duration) {
    busy_until_ps_ = t_ps + duration;
    wel_clear_at_end_ = true;
  };
  switch (op_) {
    case Op::kWren:
      if (framing(1, false)) sr_ |= kSrWel;
      break;
    case Op::kWrdi:
      if (framing(1, false)) sr_ &= static_cast<std::uint8_t>(~kSrWel);
      break;
    case Op::kWrsr:
      if (framing(2, false) && needWel()) {
        sr_ =
            static_cast<std::uint8_t>((sr_ & ~(kSrBp | kSrSrwd)) | (bytes_[1] & (kSrBp | kSrSrwd)));
        startCycle(timing_.write_status_ps);
      }
      break;
    case Op::kPp:
      if (framing(5, true) && needWel()) {
        const std::size_t a = address();
        if (isProtected(a)) {
          ++counters_.ignored_protected;
          break;
        }
        // Bytes past the end of the page wrap to its start; programming only clears bits. With
        // more than 256 bytes sent, the last 256 are programmed, from the addressed byte on.
        const std::size_t base = a & ~(kPageSize - 1);
        std::size_t off = a & (kPageSize - 1);
        for (std::uint8_t v : page_) {
          mem_[base + off] &= v;
          off = (off + 1) % kPageSize;
        }
        ++counters_.page_programs;
        startCycle(timing_.page_program_ps);
      }
      break;
    case Op::kSe:
      if (framing(4, false) && needWel()) {
        const std::size_t a = address() & ~(kSectorSize - 1);
        if (isProtected(a)) {
          ++counters_.ignored_protected;
          break;
        }
        std::fill_n(mem_.begin() + static_cast<std::ptrdiff_t>(a), kSectorSize, std::uint8_t{0xFF});
        ++counters_.sector_erases;
        startCycle(timing_.sector_erase_ps);
      }
      break;
    case Op::kBe:
      if (framing(1, false) && needWel()) {
        if ((sr_ & kSrBp) != 0) {
          ++counters_.ignored_protected;
          break;
        }
        std::fill(mem_.begin(), mem_.end(), std::uint8_t{0xFF});
        ++counters_.bulk_erases;
        startCycle(timing_.bulk_erase_ps);
      }
      break;
    case Op::kDp:
      if (framing(1, false)) {
        power_down_pending_ = true;
        power_change_ps_ = t_ps + timing_.deep_power_down_ps;
      }
      break;
    case Op::kRes:
      if (on_byte && (n == 1 || n >= 4) && deep_power_down_) {
        release_pending_ = true;
        power_change_ps_ = t_ps + timing_.release_power_down_ps;
      }
      break;
    default:  // reads end whenever S rises; unknown and ignored instructions do nothing
      break;
  }
}

}  // namespace petmoco::m25p16
