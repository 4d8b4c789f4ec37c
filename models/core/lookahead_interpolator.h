// cache2: the two-row cache the 2004 paper proposes, made to remove every three-point case
// by a look-ahead fetch unit (decoupled access / execute).
//
// Why look-ahead: with one frame-buffer read per pixel and no look-ahead, some pixels need
// two pixels never fetched before (a move down or diagonally across a row boundary); not even
// an unbounded cache helps there (measured: an ideal cache of every fetched pixel still leaves
// thousands of three-point pixels a VGA frame).  But pixels that need nothing leave their read
// slot free, and over any prefix of a scanline the fetches needed stay within the slots
// available.  So the fetch unit runs ahead of the interpolator on the coordinate stream:
//
//   distortion pipeline -> coordinate FIFO (depth D) -> interpolator
//                              \-> fetch unit (shadow of the cache tags) -> pixel FIFO -/
//
// The fetch unit sees which corners of each coming neighbourhood will be neither in the held
// neighbourhood nor in the cache when the interpolator gets there (that depends on the
// coordinates only), and reads them, at most one a clock, in that order; the interpolator
// takes them from the pixel FIFO.  Every pixel then has its four neighbours: the result is
// the four-point reference's, bit for bit.  The fetch unit starts `lead` clocks before the
// first active pixel (horizontal blanking); a pixel whose fetches are not done by its clock
// stalls the interpolator (counted; the line finishes that much later).
//
// The cache: per input column two slots, one per row parity (two block RAMs, read and written
// once a clock each), each with the pixel and a 2-bit row tag (rows yi-1 .. yi+2 told apart).
// After each pixel both right-column pixels are written back.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

#include "bilinear.h"
#include "mapping.h"

namespace lensvp::core {

struct LookaheadSchedule {
  int lead_clocks = 16;  // fetch clocks before the first active pixel (horizontal blanking)
  int coord_fifo = 8;    // how far ahead of the interpolator the fetch unit can see
};

// What one scanline took, in clocks from the start of its lead.  Pixel p enters the
// interpolator at clock go(p): lead + step·p, or go_clocks[p] when the schedule is not affine
// (cache2's stalls).  With a pacing of N clocks a pixel (the display's clock is the core's / N,
// no buffer between them) pixel p's slot is clock lead + N·p; a pixel after its slot is late.
struct LineTiming {
  std::uint64_t lead = 0;    // clocks before pixel 0 (its loads or fetches)
  std::uint64_t cycles = 0;  // clocks until the last pixel is out of the interpolator's input
  std::uint64_t stalls = 0;  // clocks the interpolator waited for a fetch past its slot
  std::uint64_t step = 1;    // clocks a pixel, when go_clocks is null
  const std::uint32_t* go_clocks = nullptr;  // per pixel, or null: affine

  std::uint64_t go(int p) const { return go_clocks ? go_clocks[p] : lead + step * std::uint64_t(p); }
};

template <int C>
class LookaheadInterpolator {
 public:
  struct Stats {
    std::uint64_t fetches = 0, lead_fetches = 0, priming_fetches = 0;
    std::uint64_t cache_reads = 0, cache_writes = 0, alias_errors = 0, stalls = 0, pixels = 0;
    std::array<std::uint64_t, 8> scenario{};
  };

  LookaheadInterpolator(int width, int height, int frac_bits, LookaheadSchedule s = {})
      : w_(width), h_(height), f_(frac_bits), s_(s), slots_(std::size_t(width) * 2), need_(std::size_t(width)),
        go_(std::size_t(width)) {}

  // Clocks per pixel slot: 1 runs as fast as the fetches allow; N > 1 paces the interpolator
  // to one pixel per N clocks (the fetch unit keeps one read a clock).
  void set_pacing(int clocks_per_pixel) { pace_ = std::uint64_t(std::max(clocks_per_pixel, 1)); }
  // A line's timing only (a line the hardware will not make, for the demand it would have
  // been): the line is run and scheduled, its counters are not kept.
  template <class Reader>
  LineTiming timing_of(const Coord* coords, int n, Reader& read) {
    const Stats st = st_;
    const std::uint64_t fetched = fetched_;
    discard_.resize(std::size_t(std::max(n, 0)) * C);
    run<false>(coords, n, discard_.data(), read);
    schedule(n);
    st_ = st;
    fetched_ = fetched;
    return line_;
  }

  // The last line's timing at another pacing (its fetch list replayed; nothing else changes).
  LineTiming timing_at(int clocks_per_pixel, int n) {
    scratch_.resize(go_.size());
    std::uint64_t lead_issued = 0;
    return replay(std::uint64_t(std::max(clocks_per_pixel, 1)), n, scratch_.data(), &lead_issued);
  }

  void begin_frame() {
    for (auto& sl : slots_) sl.valid = 0;
  }

  template <class Reader>
  void prime(const Coord* coords, int n, Reader& read) {
    const std::uint64_t before = fetched_;
    run<true>(coords, n, nullptr, read);
    st_.priming_fetches += fetched_ - before;
  }

  template <class Reader>
  void scanline(const Coord* coords, int n, std::uint8_t* out, Reader& read) {
    run<false>(coords, n, out, read);
    schedule(n);
  }

  const Stats& stats() const { return st_; }
  const LineTiming& last_line() const { return line_; }

 private:
  struct Slot {
    std::uint32_t pix = 0;    // C bytes packed
    std::uint8_t valid = 0;
    std::uint8_t tag = 0;     // row & 3
    std::int32_t row = 0;     // checker: the true row
  };

  static_assert(C >= 1 && C <= 4, "1..4 channels of 8 bits");

  static int scenario_of(int dx, int dy) {
    if (dx == 0) return dy == 0 ? 1 : dy == 1 ? 3 : dy == -1 ? 4 : 7;
    if (dx == 1) return dy == 0 ? 2 : dy == 1 ? 5 : dy == -1 ? 6 : 7;
    return 7;
  }

  // Built with shifts: a C-byte memcpy into a word stalls the load that follows it.
  static std::uint32_t load(const std::uint8_t* p) {
    std::uint32_t v = p[0];
    if constexpr (C > 1) v |= std::uint32_t(p[1]) << 8;
    if constexpr (C > 2) v |= std::uint32_t(p[2]) << 16;
    if constexpr (C > 3) v |= std::uint32_t(p[3]) << 24;
    return v;
  }

  template <bool kPriming, class Reader>
  void run(const Coord* coords, int n, std::uint8_t* out, Reader& read) {
    const int wmax = w_ - 1, hmax = h_ - 1, fmask = (1 << f_) - 1;
    std::uint32_t nb[4] = {0, 0, 0, 0};  // held neighbourhood A, B, C, D (C bytes packed)
    unsigned held = 0;
    int xp = 0, yp = 0;
    std::uint64_t fetched = 0, alias = 0;
    for (int i = 0; i < n; ++i) {
      const int xi = coords[i].x >> f_, yi = coords[i].y >> f_;
      // The held neighbourhood moves with the coordinate (scenarios of the 2004 paper).
      int scen = 0;
      if (i > 0) {
        scen = scenario_of(xi - xp, yi - yp);
        switch (scen) {
          case 1: break;
          case 2: nb[kA] = nb[kB], nb[kC] = nb[kD], held = 0x5; break;    // right
          case 3: nb[kA] = nb[kC], nb[kB] = nb[kD], held = 0x3; break;    // down
          case 4: nb[kC] = nb[kA], nb[kD] = nb[kB], held = 0xC; break;    // up
          case 5: nb[kA] = nb[kD], held = 0x1; break;                     // right-down
          case 6: nb[kC] = nb[kB], held = 0x4; break;                     // right-up
          default: held = 0;
        }
      }
      xp = xi;
      yp = yi;
      // Cache: both parity slots of the right column.
      // (clamped both ways: a coordinate off the image's left edge must not index outside)
      const int col = std::clamp(xi + 1, 0, wmax);
      Slot* pair = &slots_[std::size_t(col) * 2];
      for (int r = 0; r < 2; ++r) {
        const int corner = r ? kD : kB, row = yi + r;
        if (held >> corner & 1u) continue;
        const Slot& sl = pair[row & 1];
        if (!sl.valid || ((sl.tag - row) & 3) != 0) continue;  // 2-bit tag: this row or not
        alias += sl.row != row;
        nb[corner] = sl.pix;
        held |= 1u << corner;
      }
      // The fetch unit's work for this pixel: every corner still missing.
      if (held != 0xF)
        for (int c = 0; c < 4; ++c)
          if (!(held >> c & 1u)) {
            nb[c] = load(read(std::clamp(xi + (c & 1), 0, wmax), std::clamp(yi + (c >> 1), 0, hmax)));
            ++fetched;
          }
      held = 0xF;
      if (!kPriming) {
        need_[std::size_t(i)] = fetched;
        bilinear_genuine_px<C>(nb[kA], nb[kB], nb[kC], nb[kD], coords[i].x & fmask, coords[i].y & fmask, f_,
                               out + std::size_t(i) * C);
        ++st_.scenario[std::size_t(scen)];
      }
      // Write back the right column, each pixel in the slot of its row's parity.
      Slot& top = pair[yi & 1];
      Slot& bottom = pair[(yi + 1) & 1];
      top = {nb[kB], 1, std::uint8_t(yi & 3), yi};
      bottom = {nb[kD], 1, std::uint8_t((yi + 1) & 3), yi + 1};
    }
    fetched_ += fetched;
    st_.alias_errors += alias;
    st_.cache_reads += std::uint64_t(std::max(n, 0));
    st_.cache_writes += std::uint64_t(std::max(n, 0));
    if (!kPriming) {
      st_.fetches += fetched;
      st_.pixels += std::uint64_t(n);
    }
  }

  // Replays the line's fetch list through the (lead, FIFO depth) schedule: one fetch a clock,
  // for pixels at most coord_fifo ahead of the one being interpolated; pixel p no earlier than
  // its slot, lead + pace·p.  go[p] gets the clock pixel p went.
  LineTiming replay(std::uint64_t pace, int n, std::uint32_t* go, std::uint64_t* lead_issued) const {
    const std::uint64_t total = n ? need_[std::size_t(n - 1)] : 0;
    const std::uint64_t lead = std::uint64_t(s_.lead_clocks);
    std::uint64_t issued = 0, stalls = 0, t = 0;
    int p = 0, owner = 0;  // pixel being interpolated; pixel owning the next fetch
    while (p < n) {
      // Interpolator: from its slot on, pixel p goes once its fetches are in.
      if (t >= lead + pace * std::uint64_t(p)) {
        if (need_[std::size_t(p)] <= issued) go[p++] = std::uint32_t(t);
        else ++stalls;
      }
      // Fetch unit.
      while (owner < n && need_[std::size_t(owner)] <= issued) ++owner;
      if (issued < total && owner <= p + s_.coord_fifo) {
        ++issued;
        if (t < lead) ++*lead_issued;
      }
      ++t;
    }
    return {lead, t, stalls, pace, go};
  }

  void schedule(int n) {
    std::uint64_t lead_issued = 0;
    line_ = replay(pace_, n, go_.data(), &lead_issued);
    st_.stalls += line_.stalls;
    st_.lead_fetches += lead_issued;
  }

  int w_, h_, f_;
  LookaheadSchedule s_;
  std::vector<Slot> slots_;
  std::vector<std::uint64_t> need_;  // fetches needed up to and including pixel i
  std::vector<std::uint32_t> go_, scratch_;  // clock each pixel entered the interpolator
  std::vector<std::uint8_t> discard_;
  std::uint64_t pace_ = 1;
  std::uint64_t fetched_ = 0;
  Stats st_;
  LineTiming line_;
};

}  // namespace lensvp::core
