/* Planted bug: a k-scaling helper ported from an RV32IMFC core keeps its single-precision
 * floating-point code (forced past the assembler with `.option arch, +f`); this core has no
 * F extension.  Expected: an unhandled illegal instruction (mcause 2, mtval the fcvt.s.wu's
 * bits) in main: --fail-on-trap exits 4. */
#include "lensvp_test.h"

/* k * percent / 100, in float as the other core did it. */
static uint32_t scale_k(uint32_t k_q16, uint32_t percent) {
  uint32_t out;
  __asm__ volatile(".option push\n\t"
                   ".option arch, +f\n\t"
                   "fcvt.s.wu ft0, %1\n\t"
                   "fcvt.s.wu ft1, %2\n\t"
                   "fmul.s ft0, ft0, ft1\n\t"
                   "fcvt.wu.s %0, ft0, rtz\n\t"
                   ".option pop"
                   : "=r"(out)
                   : "r"(k_q16), "r"(percent));
  return out / 100u;
}

int main(void) {
  const uint32_t k_q16 = scale_k(19661, 105); /* 0.3 + 5 % */
  LENSVP_CHECK(k_q16 == 20644u);
  return 0;
}
