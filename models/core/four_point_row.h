// The four-point bilinear of a row of coordinates, vectorised: what Interpolator's `four` does
// for one line (corners A = (x0, y0), B = (x1, y0), C = (x0, y1), D = (x1, y1), each index
// clamped to the image, blended by bilinear_genuine_px), the same bits.  The replay of a
// cache plan (interpolator.h) computes its exact pixels with it.
//
// `frame` holds W × H pixels of `channels` bytes, rows contiguous (pixel (x, y) at
// frame + (y·W + x)·channels).  C = 1 and 3 run Google Highway code, one source compiled for
// every x86 target from SSSE3 to AVX-512 and chosen at run time, on groups of one vector's
// lanes (4 to 16 pixels) whose neighbourhoods lie inside the image; every other pixel, the
// row's tail, and every pixel on Highway's one-lane baseline (a plain x86-64 without SSSE3) go
// through the scalar code.  Nothing outside the frame is read.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mapping.h"

namespace lensvp::core {

// With `expect` given, also compares q[0..n) with it (the comparison rides on the loads the
// blend needs) and returns whether they are equal; without, returns true.
bool four_point_row(const std::uint8_t* frame, int width, int height, int channels, int frac_bits, const Coord* q,
                    int n, std::uint8_t* out, const Coord* expect = nullptr);

// The scalar code alone (the reference the vector code is tested against).
void four_point_row_scalar(const std::uint8_t* frame, int width, int height, int channels, int frac_bits,
                           const Coord* q, int n, std::uint8_t* out);

// Whether four_point_row runs vector code on this CPU (the Highway target it dispatches to
// has vectors).
bool four_point_row_vectorised();

// Tests: the Highway targets compiled here that this CPU runs (Highway's bits, best first;
// hwy::SetSupportedTargetsForTest restricts the dispatch to one), and the name of the target
// four_point_row dispatches to now.
std::vector<std::int64_t> four_point_row_targets();
std::string four_point_row_target();

}  // namespace lensvp::core
