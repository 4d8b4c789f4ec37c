// The four-point bilinear of a row of coordinates, vectorised: what Interpolator's `four` does
// for one line (corners A = (x0, y0), B = (x1, y0), C = (x0, y1), D = (x1, y1), each index
// clamped to the image, blended by bilinear_genuine_px), the same bits.  The replay of a
// cache plan (interpolator.h) computes its exact pixels with it.
//
// `frame` holds W × H pixels of `channels` bytes, rows contiguous (pixel (x, y) at
// frame + (y·W + x)·channels).  C = 1 and 3 run AVX2 code (runtime dispatch: the CPU is asked
// once) on groups of 8 pixels whose neighbourhoods lie inside the image; every other pixel, and
// every pixel without AVX2, goes through the scalar code.  Nothing outside the frame is read.
#pragma once

#include <cstdint>

#include "mapping.h"

namespace lensvp::core {

// With `expect` given, also compares q[0..n) with it (the comparison rides on the loads the
// blend needs) and returns whether they are equal; without, returns true.
bool four_point_row(const std::uint8_t* frame, int width, int height, int channels, int frac_bits, const Coord* q,
                    int n, std::uint8_t* out, const Coord* expect = nullptr);

// The scalar code alone (the reference the vector code is tested against).
void four_point_row_scalar(const std::uint8_t* frame, int width, int height, int channels, int frac_bits,
                           const Coord* q, int n, std::uint8_t* out);

// Whether four_point_row runs vector code on this CPU.
bool four_point_row_vectorised();

}  // namespace lensvp::core
