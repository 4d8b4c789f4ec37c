/* The watchdog kept alive: armed with a 20 ms timeout, kicked every millisecond of mtime for
 * 30 ms (longer than the timeout), then PASS - with time left for the console to drain, which
 * the verdict waits for.  Expected: exit 0 (the watchdog never expires while kicked). */
#include "lensvp_board.h"
#include "lensvp_hal.h"
#include "lensvp_test.h"

static uint32_t mtime_us(void) { return hal_read32(LENSVP_CLINT_BASE + LENSVP_CLINT_MTIME); }

int main(void) {
  hal_write32(LENSVP_WDT_BASE + LENSVP_WDT_TIMEOUT, 20000);
  hal_write32(LENSVP_WDT_BASE + LENSVP_WDT_CTRL, LENSVP_WDT_CTRL_EN);
  LENSVP_CHECK(hal_read32(LENSVP_WDT_BASE + LENSVP_WDT_CTRL) == LENSVP_WDT_CTRL_EN);
  for (int ms = 0; ms < 30; ++ms) {
    const uint32_t start = mtime_us();
    while (mtime_us() - start < 1000) {
    }
    LENSVP_CHECK(hal_read32(LENSVP_WDT_BASE + LENSVP_WDT_REMAINING) > 0);
    hal_write32(LENSVP_WDT_BASE + LENSVP_WDT_KICK, LENSVP_WDT_KICK_KEY);
  }
  hal_write32(LENSVP_WDT_BASE + LENSVP_WDT_CTRL, 0); /* ignored: only reset stops it */
  LENSVP_CHECK(hal_read32(LENSVP_WDT_BASE + LENSVP_WDT_CTRL) == LENSVP_WDT_CTRL_EN);
  printf("watchdog kicked 30 times\n");
  return 0;
}
