// Magnification M(k·r_u²) of the one-parameter barrel model and its 256-entry LUT
// (Gribbon, Johnston, Bailey 2003, §2.1 and §3.3).
//
// Model: r_u = r_d (1 + k r_d²).  With x_d = x_u·M, y_d = y_u·M the magnification solves
//   M = 1 / (1 + k M² r_u²)                                    (paper eq. 6)
// and depends on the product s = k·r_u² only, so one table serves every k.
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace lensvp::core {

// The fixed-point iteration of eq. 6 converges for s in (-4/27, 4).
constexpr double kConvergenceMin = -4.0 / 27.0;
constexpr double kConvergenceMax = 4.0;

class RangeError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Exact M(s) in double, by Newton iteration on the cubic k M³ r² + M - 1 = 0 (same root
// the paper's iteration converges to).  Throws RangeError outside (-4/27, 4).
double magnification_exact(double s);

// Input of the table: s = k·r_u² as unsigned Q0.16, s in [0, 1).
using KR2Q16 = std::uint32_t;
constexpr int kKR2FracBits = 16;
constexpr std::uint32_t kKR2One = 1u << kKR2FracBits;  // s = 1.0, first value out of range

// Output of the table: M as unsigned Q1.17 in [0.5, 1); in units of 2^-17.
using MagQ17 = std::uint32_t;
constexpr int kMagFracBits = 17;

// The 256-entry LUT held in one 256×16 Spartan-II block RAM.
//
// Stored word (16 bits) T[i] = round((M(i/256) - 1/2) · 2^17) - 1: M's leading 1 (the 2^-1
// bit: M is in (1/2, 1] for s in [0, 1)) is implicit and the 17 fraction bits are stored
// offset by one LSB, so that M(0) = 1 is exact (T[0] = 0xFFFF) and k = 0 is the identity.
//
// Lookup (eq. 8): idx = s >> 8, f = s & 0xFF,
//   M = 2^16 + 1 + T[idx] + floor((T[idx+1] - T[idx]) · f / 256)    (Q1.17)
// The top segment (idx = 255) has no T[256] in a 256-word block: it extrapolates with the
// slope of the segment below, read through the second port at idx-1.
class MagnificationLut {
 public:
  static constexpr int kEntries = 256;
  static constexpr int kIndexBits = 8;
  static constexpr int kStoredBits = 16;
  static constexpr std::int32_t kImplicit = (1 << 16) + 1;  // the leading 1/2 and the offset LSB

  MagnificationLut();  // builds the table from magnification_exact

  std::uint16_t stored(int index) const { return table_.at(static_cast<std::size_t>(index)); }
  const std::array<std::uint16_t, kEntries>& table() const { return table_; }

  // Interpolated M for s (Q0.16).  s >= 1.0 is refused (RangeError): the table covers [0, 1).
  MagQ17 lookup(KR2Q16 s) const {
    if (s >= kKR2One) throw RangeError("k*r_u^2 = " + std::to_string(s / double(kKR2One)) +
                                       " is outside the LUT range [0, 1)");
    return interpolate(table_.data(), s);
  }

  // The same arithmetic on a table held elsewhere (a block RAM model): no second copy.
  static MagQ17 interpolate(const std::uint16_t* table, KR2Q16 s) {
    const std::uint32_t idx = s >> kIndexBits;
    const std::int32_t f = static_cast<std::int32_t>(s & 0xFFu);
    const std::int32_t lo = table[idx];
    const std::int32_t slope = idx + 1 < kEntries ? std::int32_t(table[idx + 1]) - lo
                                                  : lo - std::int32_t(table[idx - 1]);
    // Arithmetic shift = floor, as a hardware shifter does.
    return static_cast<MagQ17>(kImplicit + lo + ((slope * f) >> kIndexBits));
  }

  // Stored word i as the M it stands for.
  static double stored_value(std::uint16_t word) {
    return (kImplicit + word) / double(1 << kMagFracBits);
  }

  static std::uint16_t entry_for(double m);  // the word stored for an exact M

  struct Accuracy {
    double worst_abs_error;  // max |M_lut - M_exact| over all 65,536 inputs
    double bits;             // -log2(worst_abs_error)
    KR2Q16 worst_input;      // s (Q0.16) where it occurs
  };
  Accuracy accuracy() const;  // exhaustive over every 16-bit s

 private:
  std::array<std::uint16_t, kEntries> table_{};
};

}  // namespace lensvp::core
