/* lensvp_test.h - the firmware test runtime (sw/hal/start_test.c).
 *
 * A firmware test is ordinary C with `int main(void)`: crt0 calls lensvp_start(), which calls
 * main(); 0 is PASS on the test finisher (lensvp_board.h), any other value FAIL with it as the
 * code (clamped to 1..0xFFFF).  Before the verdict the console is flushed, so everything the
 * test printed is out.  An exception is not a verdict: it is recorded in lensvp_last_trap and
 * the core stops (all interrupts off, wfi) for the platform (--fail-on-trap) to diagnose.
 */
#ifndef LENSVP_TEST_H
#define LENSVP_TEST_H

#include <stdint.h>

#include "lensvp_boot.h"
#include "lensvp_console.h"

#ifdef __cplusplus
extern "C" {
#endif

int main(void);

/* Explicit verdicts; neither returns.  A code of 0 is sent as 1 (0 would read as a pass). */
__attribute__((noreturn)) void lensvp_test_pass(void);
__attribute__((noreturn)) void lensvp_test_fail(unsigned code);

/* The machine external interrupt (the correction hardware's irq, when a test enables
 * mie.MEIE and mstatus.MIE).  Weak: the default does nothing. */
void lensvp_test_isr(void);

/* Where an exception stopped the test; zero while none happened. */
extern struct lensvp_trap_record lensvp_last_trap;

__attribute__((noreturn)) void lensvp_test_check_failed(const char *file, unsigned line, const char *cond);

#ifdef __FILE_NAME__
#define LENSVP_TEST_FILE __FILE_NAME__ /* the name alone: CMake compiles by absolute path */
#else
#define LENSVP_TEST_FILE __FILE__
#endif

/* Prints "FAIL file:line: cond" on the console and fails with the line number as the code. */
#define LENSVP_CHECK(cond) \
  ((cond) ? (void)0 : lensvp_test_check_failed(LENSVP_TEST_FILE, (unsigned)__LINE__, #cond))

#ifdef __cplusplus
}
#endif

#endif /* LENSVP_TEST_H */
