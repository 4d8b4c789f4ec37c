// Per-pixel timing loops of the display path in SIMD (Google Highway, run-time dispatch, as
// the resampler core's rows): the same double arithmetic per pixel as the one-at-a-time loops
// they replace (no fused multiply-add, no reassociation), so the same bits.
#pragma once

#include <cstdint>

namespace lensvp::models::pixel_times {

// The output FIFO (fifo_timing.h) for pixels x0 .. x0 + n - 1 of a line while the producer's
// hold stays `hold`: pixel j is held up when free_at[j] + write_sync > exit[j] + hold.  Times
// the leading pixels that are not (ready[j] = (exit[j] + hold) + sync_read, read_at[j] = the
// later of it and the pixel's display time row_shown + (x0 + j)·pixel_ps) and returns how many.
// A slot of read_at may be one of free_at only for a pixel that reads before (j' < j): each
// pixel's free time is loaded before any later pixel's read time is stored, as one by one.
int time_unheld(const double* free_at, const double* exit, int n, double write_sync, double hold, double sync_read,
                double row_shown, double pixel_ps, int x0, double* ready, double* read_at);

// Pixels x < width with slack0 + step·x - ready[x] < -tolerance (late_pixels.h).
std::uint64_t count_late(double slack0, double step, const double* ready, int width, double tolerance);

// out[x] = first + step·x, or first + offsets[x] (offsets non-null), for x < n.
void line_times(double first, double step, const double* offsets, int n, double* out);
// v[x] -= c for x < n.
void subtract(double* v, double c, int n);

}  // namespace lensvp::models::pixel_times
