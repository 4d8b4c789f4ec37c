/* What both runtimes (start_rv32.c, start_test.c) do with an exception: it is a firmware bug,
 * not something to serve - keep what happened in lensvp_last_trap (for the debugger and the
 * platform's --stats) and stop serving: every interrupt disabled, so wfi sleeps for good,
 * inside the handler (which lensvp run --fail-on-trap reports as an exception left unhandled,
 * with pc, mcause, mtval and symbol). */
#ifndef LENSVP_STOP_AT_EXCEPTION_H
#define LENSVP_STOP_AT_EXCEPTION_H

#include "lensvp_boot.h"
#include "lensvp_hal.h"

static inline void lensvp_stop_at_exception(struct lensvp_trap_record *record, uint32_t mcause, uint32_t mepc,
                                            uint32_t mtval) {
  record->mcause = mcause;
  record->mepc = mepc;
  record->mtval = mtval;
  __asm__ volatile("csrw mie, zero");
  for (;;) hal_wait_for_interrupt();
}

#endif /* LENSVP_STOP_AT_EXCEPTION_H */
