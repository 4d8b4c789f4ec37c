// Bilinear interpolators fed by a single-port frame buffer (Gribbon & Bailey 2004).
//
//   four    reference: all four neighbours read from the frame buffer, four reads a pixel.
//   cache1  the paper's streaming interpolator: one frame-buffer read a pixel; the rest from
//           the previous neighbourhood and a one-row cache (one entry per input column:
//           pixel + y-offset bit).  The bottom-right pixel of each neighbourhood is written
//           back.  A corner that cannot be had is estimated by the planar patch
//           (three-point interpolation).
//   cache2  the two-row cache the paper proposes: per column the pixel of each of two
//           consecutive rows and a 2-bit row tag.
//
// Scan order and what the hardware does outside the active line (all counted):
//   - frame start: the cache's valid bits are cleared and the first row of coordinates is
//     sent twice (priming, 2004 §4.5): the first pass fills the cache, its pixels are dropped;
//     its frame-buffer reads happen in vertical blanking.
//   - line start: the first pixel's 2×2 neighbourhood is read in horizontal blanking (four
//     reads while the display is blanked), so every active pixel then needs one read.
//   - each active pixel: exactly one frame-buffer read (a pixel that needs none re-reads its
//     bottom-right neighbour, as a fixed hardware schedule would).
//
// Scenarios (2004 Fig. 3), from the integer neighbourhood position (xi, yi) relative to the
// previous one: 1 same, 2 right, 3 down, 4 up, 5 right-down, 6 right-up; 0 marks a line
// start and 7 any other jump (a step of more than one pixel, outside the method's premise).
//
// The frame buffer is a Reader: `const std::uint8_t* operator()(int x, int y)` returning the
// C bytes of pixel (x, y), coordinates already clamped to the image.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "bilinear.h"
#include "mapping.h"

namespace lensvp::core {

enum class InterpVariant { four, cache1, cache2 };
const char* to_string(InterpVariant v);
InterpVariant interp_variant_from_string(const std::string& s);  // "four" | "cache1" | "cache2"

// How an output pixel was made (per-pixel report for verification).
enum class PixelKind : std::uint8_t {
  exact = 0,        // all four neighbours genuine: equals the four-point reference
  three_point = 1,  // one corner estimated by the planar patch
  degraded = 2,     // two or more corners missing
  alias = 3,        // a cache tag was read as the wrong row: a wrong pixel was used
};

constexpr int kScenarioLineStart = 0;
constexpr int kScenarioJump = 7;
constexpr int kScenarioSlots = 8;

struct InterpCounters {
  std::uint64_t output_pixels = 0;
  std::uint64_t framestore_reads = 0;  // reads issued for active (displayed) pixels
  std::uint64_t blanking_reads = 0;    // line-start neighbourhood loads, horizontal blanking
  std::uint64_t priming_reads = 0;     // the first row sent twice, vertical blanking
  std::uint64_t cache_reads = 0;
  std::uint64_t cache_writes = 0;
  std::array<std::uint64_t, kScenarioSlots> scenario{};
  std::array<std::uint64_t, kScenarioSlots> three_point_by_scenario{};
  std::uint64_t three_point_pixels = 0;
  std::uint64_t degraded_pixels = 0;     // more than one corner missing: nearest known used
  std::uint64_t cache_alias_errors = 0;  // a cache tag read as the wrong row (checker only)

  InterpCounters& operator+=(const InterpCounters& o);
  double framestore_reads_per_pixel() const {
    return output_pixels ? double(framestore_reads) / double(output_pixels) : 0.0;
  }
};

// Storage a cache variant needs, for block-RAM sizing: entries × bits.
struct CacheGeometry {
  int entries = 0;
  int bits_per_entry = 0;
};

template <int C>
class Interpolator {
 public:
  static_assert(C >= 1 && C <= 4, "1..4 channels of 8 bits");

  Interpolator(InterpVariant variant, int width, int height, int frac_bits)
      : variant_(variant), w_(width), h_(height), f_(frac_bits),
        row_(std::size_t(variant == InterpVariant::four ? 0 : width)) {
    if (width < 2 || height < 2) throw std::invalid_argument("interpolator needs an image of at least 2x2");
    if (frac_bits < 1 || frac_bits > 10) throw std::invalid_argument("fraction bits must be 1..10");
  }

  InterpVariant variant() const { return variant_; }
  CacheGeometry cache_geometry() const {
    switch (variant_) {
      case InterpVariant::four: return {0, 0};
      case InterpVariant::cache1: return {w_, 8 * C + 1};      // pixel + y-offset bit
      default: return {w_, 2 * 8 * C + 2};                     // two pixels + 2-bit row tag
    }
  }

  // Vertical blanking: invalidate the cache.
  void begin_frame() {
    for (auto& e : row_) e.slot[0].valid = e.slot[1].valid = 0;
  }

  // First row of coordinates sent once more before the frame (outputs dropped).
  template <class Reader>
  void prime(const Coord* coords, int n, Reader& read) {
    if (variant_ == InterpVariant::four) return;
    run_line<true>(coords, n, nullptr, read, nullptr);
  }

  // One output scanline: n coordinates in, n pixels (C bytes each) out.
  // `kinds`, if given, receives a PixelKind per pixel.
  template <class Reader>
  void scanline(const Coord* coords, int n, std::uint8_t* out, Reader& read, std::uint8_t* kinds = nullptr) {
    if (variant_ == InterpVariant::four) {
      four_point_line(coords, n, out, read);
      if (kinds) std::fill(kinds, kinds + n, std::uint8_t(PixelKind::exact));
      return;
    }
    run_line<false>(coords, n, out, read, kinds);
  }

  const InterpCounters& counters() const { return n_; }
  void reset_counters() { n_ = InterpCounters{}; }

 private:
  // One cache entry (one input column).  `row` is the checker's record of the true row,
  // not hardware: the hardware holds only the tag bits.
  struct Slot {
    std::uint8_t pix[C];
    std::uint8_t valid = 0;
    std::uint8_t tag = 0;    // cache1: row & 1 (the y-offset bit); cache2: row & 3
    std::int32_t row = 0;    // checker
  };
  // cache1 uses slot[0]; cache2 keeps one slot per row parity (two block RAMs, even and
  // odd input rows, each read and written once a clock).
  struct Entry {
    Slot slot[2];
  };

  int clamp_x(int x) const { return x < 0 ? 0 : (x >= w_ ? w_ - 1 : x); }
  int clamp_y(int y) const { return y < 0 ? 0 : (y >= h_ ? h_ - 1 : y); }

  template <class Reader>
  void fetch(Reader& read, int x, int y, int* dst) {
    const std::uint8_t* p = read(clamp_x(x), clamp_y(y));
    for (int ch = 0; ch < C; ++ch) dst[ch] = p[ch];
  }

  template <class Reader>
  void four_point_line(const Coord* coords, int n, std::uint8_t* out, Reader& read) {
    int v[4][C];
    for (int i = 0; i < n; ++i) {
      const Split sx = split(coords[i].x, f_), sy = split(coords[i].y, f_);
      fetch(read, sx.i, sy.i, v[kA]);
      fetch(read, sx.i + 1, sy.i, v[kB]);
      fetch(read, sx.i, sy.i + 1, v[kC]);
      fetch(read, sx.i + 1, sy.i + 1, v[kD]);
      for (int ch = 0; ch < C; ++ch)
        out[i * C + ch] = bilinear(v[kA][ch], v[kB][ch], v[kC][ch], v[kD][ch], sx.f, sy.f, f_);
    }
    n_.framestore_reads += 4u * std::uint64_t(n);
    n_.output_pixels += std::uint64_t(n);
  }

  template <bool kPriming, class Reader>
  void run_line(const Coord* coords, int n, std::uint8_t* out, Reader& read, std::uint8_t* kinds) {
    if (n <= 0) return;
    std::uint64_t& active_reads = kPriming ? n_.priming_reads : n_.framestore_reads;
    // Horizontal (or, priming, vertical) blanking: load the first neighbourhood.
    {
      const Split sx = split(coords[0].x, f_), sy = split(coords[0].y, f_);
      xp_ = sx.i;
      yp_ = sy.i;
      fetch(read, xp_, yp_, nb_[kA]);
      fetch(read, xp_ + 1, yp_, nb_[kB]);
      fetch(read, xp_, yp_ + 1, nb_[kC]);
      fetch(read, xp_ + 1, yp_ + 1, nb_[kD]);
      held_ = 0xF;
      taint_ = 0;
      (kPriming ? n_.priming_reads : n_.blanking_reads) += 4;
    }
    for (int i = 0; i < n; ++i) {
      const Split sx = split(coords[i].x, f_), sy = split(coords[i].y, f_);
      const int xi = sx.i, yi = sy.i;
      const int scen = i == 0 ? kScenarioLineStart : shift_neighbourhood(xi - xp_, yi - yp_);
      unsigned known = held_;
      xp_ = xi;
      yp_ = yi;

      // Cache read at the right column.
      Entry& e = row_[std::size_t(clamp_x(xi + 1))];
      ++n_.cache_reads;
      known = use_cache_entry(e, yi, known);

      // The one frame-buffer read: a missing right-column pixel first, bottom-right before
      // top-right (the bottom-right is what the cache keeps for the next line),
      // then the left column; with nothing missing, the bottom-right is read again.
      unsigned missing = ~known & 0xFu;
      static constexpr int kFetchOrder[4] = {kD, kB, kA, kC};
      int target = kD;
      for (int c : kFetchOrder)
        if (missing & (1u << c)) {
          target = c;
          break;
        }
      fetch(read, xi + (target & 1), yi + (target >> 1), nb_[target]);
      ++active_reads;
      known |= 1u << target;
      taint_ &= ~(1u << target);
      missing = ~known & 0xFu;

      held_ = known;  // estimated corners are never reused as genuine pixels
      PixelKind kind = taint_ ? PixelKind::alias : PixelKind::exact;
      if (missing) {
        kind = __builtin_popcount(missing) == 1 ? PixelKind::three_point : PixelKind::degraded;
        if (__builtin_popcount(missing) == 1) {
          const int m = __builtin_ctz(missing);
          for (int ch = 0; ch < C; ++ch) {
            const int v[4] = {nb_[kA][ch], nb_[kB][ch], nb_[kC][ch], nb_[kD][ch]};
            nb_[m][ch] = planar_estimate(m, v);
          }
          if (!kPriming) {
            ++n_.three_point_pixels;
            ++n_.three_point_by_scenario[std::size_t(scen)];
          }
        } else {
          for (int c = 0; c < 4; ++c)
            if (missing & (1u << c))
              for (int ch = 0; ch < C; ++ch) nb_[c][ch] = nb_[target][ch];
          if (!kPriming) ++n_.degraded_pixels;
        }
      }

      if (!kPriming) {
        for (int ch = 0; ch < C; ++ch)
          out[i * C + ch] = bilinear(nb_[kA][ch], nb_[kB][ch], nb_[kC][ch], nb_[kD][ch], sx.f, sy.f, f_);
        ++n_.scenario[std::size_t(scen)];
        if (kinds) kinds[i] = std::uint8_t(kind);
      }

      write_cache(e, yi);
    }
    if (!kPriming) n_.output_pixels += std::uint64_t(n);
  }

  // Which previous corner becomes which current corner, per scenario: kMoves[s][to] is the
  // previous corner that lands on `to`, or -1.
  static constexpr int kMoves[kScenarioSlots][4] = {
      {-1, -1, -1, -1}, {kA, kB, kC, kD}, {kB, -1, kD, -1}, {kC, kD, -1, -1},
      {-1, -1, kA, kB}, {kD, -1, -1, -1}, {-1, -1, kB, -1}, {-1, -1, -1, -1}};

  static int scenario_of(int dx, int dy) {
    if (dx == 0) return dy == 0 ? 1 : dy == 1 ? 3 : dy == -1 ? 4 : kScenarioJump;
    if (dx == 1) return dy == 0 ? 2 : dy == 1 ? 5 : dy == -1 ? 6 : kScenarioJump;
    return kScenarioJump;
  }

  static unsigned moved_mask(unsigned mask, int scen) {
    unsigned out = 0;
    for (int to = 0; to < 4; ++to) {
      const int from = kMoves[scen][to];
      if (from >= 0) out |= ((mask >> from) & 1u) << to;
    }
    return out;
  }

  // Moves the held neighbourhood to the new position; returns the scenario.
  int shift_neighbourhood(int dx, int dy) {
    const int scen = scenario_of(dx, dy);
    if (scen == 1) return scen;
    int moved[4][C]{};
    for (int to = 0; to < 4; ++to) {
      const int from = kMoves[scen][to];
      if (from >= 0)
        for (int ch = 0; ch < C; ++ch) moved[to][ch] = nb_[from][ch];
    }
    for (int to = 0; to < 4; ++to)
      if (kMoves[scen][to] >= 0)
        for (int ch = 0; ch < C; ++ch) nb_[to][ch] = moved[to][ch];
    held_ = moved_mask(held_, scen);
    taint_ = moved_mask(taint_, scen);
    return scen;
  }

  // Decodes a tag the way the hardware can and takes what the slot offers.
  // cache1: the y-offset bit has the parity of yi -> top-right, else bottom-right.
  // cache2: a 2-bit tag tells rows yi-1 .. yi+2 apart.
  unsigned take_slot(const Slot& s, int yi, unsigned known) {
    if (!s.valid) return known;
    int row;
    if (variant_ == InterpVariant::cache1) {
      row = ((s.tag ^ yi) & 1) ? yi + 1 : yi;
    } else {
      const int delta = (s.tag - yi) & 3;  // 0: yi, 1: yi+1, 2: yi+2, 3: yi-1
      row = delta == 3 ? yi - 1 : yi + delta;
      if (row != yi && row != yi + 1) return known;
    }
    const int corner = row == yi ? kB : kD;
    if (known & (1u << corner)) return known;
    if (row != s.row) {
      ++n_.cache_alias_errors;  // the hardware takes a pixel of another row
      taint_ |= 1u << corner;
    }
    for (int ch = 0; ch < C; ++ch) nb_[corner][ch] = s.pix[ch];
    return known | (1u << corner);
  }

  unsigned use_cache_entry(const Entry& e, int yi, unsigned known) {
    known = take_slot(e.slot[0], yi, known);
    if (variant_ == InterpVariant::cache2) known = take_slot(e.slot[1], yi, known);
    return known;
  }

  void put_slot(Slot& s, int corner, int row, int tag_mask) {
    for (int ch = 0; ch < C; ++ch) s.pix[ch] = static_cast<std::uint8_t>(nb_[corner][ch]);
    s.tag = static_cast<std::uint8_t>(row & tag_mask);
    s.row = row;
    s.valid = 1;
  }

  // cache1 keeps the bottom-right pixel (the paper's choice: the likeliest to be needed by
  // the next line); cache2 keeps both right-column pixels, each in its row-parity slot.
  void write_cache(Entry& e, int yi) {
    bool wrote = false;
    if (variant_ == InterpVariant::cache1) {
      if (held_ & (1u << kD)) put_slot(e.slot[0], kD, yi + 1, 1), wrote = true;
    } else {
      if (held_ & (1u << kB)) put_slot(e.slot[yi & 1], kB, yi, 3), wrote = true;
      if (held_ & (1u << kD)) put_slot(e.slot[(yi + 1) & 1], kD, yi + 1, 3), wrote = true;
    }
    n_.cache_writes += wrote;
  }

  InterpVariant variant_;
  int w_, h_, f_;
  std::vector<Entry> row_;
  int nb_[4][C]{};  // held neighbourhood A, B, C, D
  unsigned held_ = 0;   // corners holding genuine frame-buffer pixels
  unsigned taint_ = 0;  // corners holding a pixel of the wrong row (cache alias)
  int xp_ = 0, yp_ = 0;
  InterpCounters n_;
};

}  // namespace lensvp::core
