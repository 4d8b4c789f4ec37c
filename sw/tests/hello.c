/* hello: the console on the UART and printf's conversions.  Expected on the console:
 *   hello from the rv32 core
 *   number -42, unsigned 3000000000, hex 0x4c565031, string "LVP1", char 'k'
 *   [    7] [7    ] [00007] [le] [0x40000000] 100%
 * then PASS (exit 0). */
#include "lensvp_regs.h"
#include "lensvp_test.h"

int main(void) {
  puts("hello from the rv32 core");
  printf("number %d, unsigned %u, hex 0x%08x, string \"%s\", char '%c'\n", -42, 3000000000u,
         (unsigned)LENSVP_ID_VALUE, "LVP1", 'k');
  printf("[%5d] [%-5d] [%05d] [%.2s] [%p] 100%%\n", 7, 7, 7, "lens", (void *)(uintptr_t)LENSVP_REGS_BASE);
  return 0;
}
