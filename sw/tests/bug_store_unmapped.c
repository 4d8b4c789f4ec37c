/* Planted bug: the test's own register macro has the correction hardware's base mistyped,
 * 0x40100000 for 0x40000000 (LENSVP_REGS_BASE), so its first access - the K write - goes
 * where nothing is mapped.  Expected: an unhandled store access fault (mcause 7, mtval
 * 0x4010000c) in main: --fail-on-trap exits 4. */
#include "lensvp_regs.h"
#include "lensvp_test.h"

#define CORR_BASE     UINT32_C(0x40100000) /* the bug: should be 0x40000000 */
#define CORR_REG(off) (*(volatile uint32_t *)(uintptr_t)(CORR_BASE + (off)))

int main(void) {
  const uint32_t k_q16 = 19661; /* 0.3 */
  CORR_REG(LENSVP_REG_K) = k_q16;
  LENSVP_CHECK(CORR_REG(LENSVP_REG_K) == k_q16);
  LENSVP_CHECK(CORR_REG(LENSVP_REG_ID) == LENSVP_ID_VALUE);
  return 0;
}
