/* uart_echo: reads one line from the UART (polled, blocking) and prints it back.  Run with
 * --console-in FILE, FILE holding a line ended by '\n' (a '\r' before it is dropped), e.g.
 * "lens": expected "echo: lens" and PASS (exit 0); an empty line fails with code 1.
 * Without input the test waits for ever: no verdict. */
#include "lensvp_test.h"

#define LINE_LEN 80 /* longer lines are cut here */

int main(void) {
  char line[LINE_LEN + 1];
  int len = 0;
  for (int c; (c = lensvp_uart_getc_blocking()) != '\n';) {
    if (c != '\r' && len < LINE_LEN) line[len++] = (char)c;
  }
  line[len] = '\0';
  printf("echo: %s\n", line);
  return len > 0 ? 0 : 1;
}
