/* Planted bug: calibration records - a tag byte, then a 32-bit little-endian value - are
 * parsed by casting the byte pointer to the value to uint32_t *, not by assembling bytes; the
 * value sits at an odd address.  Expected: an unhandled load address misaligned (mcause 4,
 * mtval = &lensvp_cal_records[1], odd) in main: --fail-on-trap exits 4. */
#include "lensvp_test.h"

#define TAG_END 0x00u
#define TAG_K   0x4Bu /* 'K' */
#define RECORD_BYTES 5u

/* As a loader leaves them in RAM (not static: the parser cannot know the bytes). */
uint8_t lensvp_cal_records[] __attribute__((aligned(4))) = {
    TAG_K, 0xCD, 0x4C, 0x00, 0x00, /* k = 0x4CCD, 0.3 in Q16.16 */
    TAG_END,
};

static uint32_t record_value(const uint8_t *record) {
  return *(const uint32_t *)(record + 1); /* the bug: a word load from record + 1 */
}

int main(void) {
  uint32_t k_q16 = 0;
  for (const uint8_t *r = lensvp_cal_records; r[0] != TAG_END; r += RECORD_BYTES) {
    if (r[0] == TAG_K) k_q16 = record_value(r);
  }
  LENSVP_CHECK(k_q16 == 0x4CCDu);
  return 0;
}
