/* Magnification LUT in integers only, bit-identical to core::MagnificationLut.
 *
 * M(s) is the root in (1/2, 1] of g(M) = s M^3 + M - 1 (increasing in M).  The stored word
 * needs N = round(M 2^17); N is the largest integer with M >= (N - 1/2) / 2^17, i.e. with
 * g(q / 2^18) <= 0 for q = 2N - 1.  With s = i/256, multiplying g by 2^62 gives the exact
 * integer test  i q^3 + q 2^44 <= 2^62  (all terms < 2^63 for i < 256, q <= 2^18 + 1), so a
 * binary search over N in [2^16, 2^17] finds N exactly.  (M is irrational for i > 0, so no
 * rounding tie can occur; for i = 0, M = 1 exactly.)
 */
#include "lensvp_fw.h"

static int below_or_at_root(uint32_t i, uint64_t q) {
  const uint64_t lhs = (uint64_t)i * q * q * q + (q << 44);
  return lhs <= ((uint64_t)1 << 62);
}

uint16_t lensvp_lut_entry(unsigned index) {
  const uint32_t i = index & 0xFFu;
  uint32_t lo = 1u << 16;       /* M >= 1/2: holds for every s < 1 */
  uint32_t hi = (1u << 17) + 1; /* M < (2^17 + 1/2) / 2^17: fails */
  while (lo + 1 < hi) {
    const uint32_t mid = lo + (hi - lo) / 2;
    if (below_or_at_root(i, 2u * (uint64_t)mid - 1)) lo = mid; else hi = mid;
  }
  const int32_t word = (int32_t)lo - ((1 << 16) + 1);
  if (word < 0) return 0;
  if (word > 0xFFFF) return 0xFFFF;
  return (uint16_t)word;
}

void lensvp_lut_build(uint16_t table[256]) {
  for (unsigned i = 0; i < 256u; ++i) table[i] = lensvp_lut_entry(i);
}
