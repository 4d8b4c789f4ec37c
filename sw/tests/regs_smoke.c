/* regs_smoke: the correction hardware's registers as the core reaches them over the bus: ID
 * reads "LVP1", K keeps what is written, NORM_SHIFT keeps its 6 bits only.  The values are
 * ones the hardware accepts (nothing is enabled), so no error bit is set.
 * Expected: PASS (exit 0); a failed check prints "FAIL regs_smoke.c:<line>: ..." and fails
 * with the line as the code (exit 3). */
#include "lensvp_hal.h"
#include "lensvp_regs.h"
#include "lensvp_test.h"

static uint32_t reg_read(uint32_t off) { return hal_read32(LENSVP_REGS_BASE + off); }
static void reg_write(uint32_t off, uint32_t v) { hal_write32(LENSVP_REGS_BASE + off, v); }

int main(void) {
  LENSVP_CHECK(reg_read(LENSVP_REG_ID) == LENSVP_ID_VALUE);

  const uint32_t k_q16 = 19661; /* 0.3 */
  reg_write(LENSVP_REG_K, k_q16);
  LENSVP_CHECK(reg_read(LENSVP_REG_K) == k_q16);
  reg_write(LENSVP_REG_K, 0);
  LENSVP_CHECK(reg_read(LENSVP_REG_K) == 0);

  reg_write(LENSVP_REG_NORM_SHIFT, 0xFFu);
  LENSVP_CHECK(reg_read(LENSVP_REG_NORM_SHIFT) == LENSVP_NORM_SHIFT_MASK);
  reg_write(LENSVP_REG_NORM_SHIFT, 0);
  return 0;
}
