// The bank of FIR filters indexed by sub-pixel phase (Přibyl & Zemčík 2010, eq. 3).
//
// Phase p of P stands for the fraction t = p/P.  A filter of `taps` coefficients is applied to
// input samples base + first_tap(p) ... base + first_tap(p) + taps - 1, where base is the
// integer part of the position: for an odd tap count the window is centred on the nearest
// sample (it moves one right for t > 1/2), so phase P-p is phase p mirrored.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace lensvp::resampler {

enum class Window { lanczos, hann, blackman };
const char* to_string(Window w);
Window window_from_string(const std::string& s);  // "lanczos" | "hann" | "blackman"

struct FirBank {
  int taps = 7, phases = 16;
  int frac_bits = 14;                 // coefficient format, signed Q1.14
  std::vector<std::int32_t> coeffs;   // phases x taps; every phase sums to exactly 1 << frac_bits
  const std::int32_t* phase(int p) const { return coeffs.data() + p * taps; }
  // Offset of the first tap from the position's integer part.
  int first_tap(int p) const { return -((taps - 1) / 2) + ((taps % 2 == 1 && 2 * p > phases) ? 1 : 0); }
};

// Windowed sinc of half-width taps/2 (Lanczos: sinc(x)·sinc(2x/taps)), each phase normalised
// to DC gain 1 in double, rounded to Q1.14 and the rounding residue given to the taps whose
// rounding lost most (ties: lower tap), keeping self-symmetric phases symmetric; phases above
// P/2 are the mirror images of those below.  taps 2..16, phases 2..256.
FirBank make_fir_bank(int taps = 7, int phases = 16, Window w = Window::lanczos);

// Throws std::invalid_argument unless the bank's sizes agree and no phase can overflow the
// 32-bit accumulator on 16-bit samples.
void check_bank(const FirBank& b);

}  // namespace lensvp::resampler
