// The coordinates a frame plan was made for (cache1's plan in interpolator.h, cache2's in
// lookahead_interpolator.h; README.md, "The frame plan").  A plan holds while every row of a
// frame is the row it was built on.  Two ways to know that:
//   - compared: the last frame's priming row and lines are kept here, and each row is compared
//     with its keeper (and kept for the next frame when it differs);
//   - by place and id: the caller gives its frame of coordinates and an id that changes with
//     its contents (set_frame; the distortion unit's latched mapping), and a row is the plan's
//     when it is that frame's row at that place, under the same id.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "four_point_row.h"
#include "mapping.h"

namespace lensvp::core {

// Row 0 of a reader whose W × H pixels of C bytes are one block, rows W·C bytes apart, else
// null (a plan needs the frame as one block: it reads its corners by pixel index).
template <int C, class Reader>
const std::uint8_t* flat_base(Reader& read, int w, int h) {
  const std::uint8_t* base = read(0, 0);
  const std::size_t row = std::size_t(w) * C;
  if (read(0, 1) != base + row || read(w - 1, h - 1) != base + (std::size_t(h) - 1) * row + std::size_t(w - 1) * C)
    return nullptr;
  return base;
}

class PlanCoordinates {
 public:
  PlanCoordinates(int width, int height) : w_(width), h_(height) {}

  // The caller's frame of coordinates by place and id (id 0: none, rows compared).
  void set_frame(const Coord* frame, std::uint64_t id) {
    given_ = id ? frame : nullptr;
    given_id_ = id;
  }
  // A frame starts (its priming pass, every row whole from one block of pixels).
  void begin_frame() {
    const bool by_place = given_ != nullptr;
    if (by_place != by_place_ || (by_place && given_id_ != last_id_)) full_ = false;  // other coordinates
    by_place_ = by_place;
    last_id_ = given_id_;
    if (by_place) std::vector<Coord>().swap(kept_);
    else if (kept_.size() != rows_size()) kept_.assign(rows_size(), {});
    same_ = full_;
  }
  // The frame's last line was seen whole: the next frame can be compared with this one.
  void end_frame() { full_ = true; }
  // This frame leaves the plans (a row not whole, another reader): nothing is known of it.
  void forget_frame() { same_ = full_ = false; }
  // Frees the kept rows.
  void release() {
    std::vector<Coord>().swap(kept_);
    full_ = false;
  }

  // Whether row `line` (-1: the priming row) and every row of this frame before it are the
  // last frame's; a differing row is kept for the next frame.
  bool same_row(int line, const Coord* coords) {
    if (by_place_) {
      if (same_ && coords == row(line)) return true;
      same_ = false;
      return false;
    }
    Coord* mine = kept_.data() + std::size_t(line + 1) * std::size_t(w_);
    if (same_ && std::memcmp(mine, coords, std::size_t(w_) * sizeof(Coord)) == 0) return true;
    same_ = false;
    std::memcpy(mine, coords, std::size_t(w_) * sizeof(Coord));
    return false;
  }
  // Row `line` of the frame the plan was made for (-1: the priming row; by place, row 0).
  const Coord* row(int line) const {
    if (by_place_) return given_ + std::size_t(std::max(line, 0)) * std::size_t(w_);
    return kept_.data() + std::size_t(line + 1) * std::size_t(w_);
  }
  // A replayed line's four-point row of `coords` from `base` into `out`, when `coords` is row
  // `line` of the plan's frame (compared rows: the comparison rides on the blend's loads).
  // False: the row differs (not yet kept: same_row does that) and `out` is to be made again.
  bool four_point_if_same(int line, const Coord* coords, const std::uint8_t* base, int channels, int frac_bits,
                          std::uint8_t* out) {
    if (by_place_) {
      if (!same_row(line, coords)) return false;
      four_point_row(base, w_, h_, channels, frac_bits, coords, w_, out);
      return true;
    }
    return four_point_row(base, w_, h_, channels, frac_bits, coords, w_, out, row(line));
  }

 private:
  std::size_t rows_size() const { return std::size_t(h_ + 1) * std::size_t(w_); }

  int w_, h_;
  std::vector<Coord> kept_;          // compared: the priming row and every line of the last frame
  const Coord* given_ = nullptr;     // by place: the caller's frame
  std::uint64_t given_id_ = 0, last_id_ = 0;
  bool by_place_ = false;            // the plan's rows are the caller's frame
  bool full_ = false;                // the last frame was seen whole (its rows are known)
  bool same_ = false;                // every row of this frame so far is the last frame's
};

}  // namespace lensvp::core
