/* fails: fails on purpose with code 7, to show a FAIL verdict reaching the platform.
 * Expected: "fails: failing on purpose with code 7" on the console, then FAIL with code 7
 * (exit 3, the code in --stats). */
#include "lensvp_test.h"

int main(void) {
  printf("fails: failing on purpose with code %d\n", 7);
  lensvp_test_fail(7);
}
