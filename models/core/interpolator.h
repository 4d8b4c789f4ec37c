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
#include <cstring>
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
      : variant_(variant), w_(width), h_(height), f_(frac_bits) {
    if (width < 2 || height < 2) throw std::invalid_argument("interpolator needs an image of at least 2x2");
    if (frac_bits < 1 || frac_bits > 10) throw std::invalid_argument("fraction bits must be 1..10");
    const std::size_t slots = variant == InterpVariant::four ? 0
                              : std::size_t(width) * (variant == InterpVariant::cache2 ? 2 : 1);
    slot_.resize(slots);
    slot_row_.resize(slots);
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
    for (auto& s : slot_) s.valid = 0;
  }

  // First row of coordinates sent once more before the frame (outputs dropped).
  template <class Reader>
  void prime(const Coord* coords, int n, Reader& read) {
    if (variant_ == InterpVariant::cache1) run_line<true, false>(coords, n, nullptr, read, nullptr);
    if (variant_ == InterpVariant::cache2) run_line<true, true>(coords, n, nullptr, read, nullptr);
  }

  // One output scanline: n coordinates in, n pixels (C bytes each) out.
  // `kinds`, if given, receives a PixelKind per pixel.
  template <class Reader>
  void scanline(const Coord* coords, int n, std::uint8_t* out, Reader& read, std::uint8_t* kinds = nullptr) {
    switch (variant_) {
      case InterpVariant::four:
        four_point_line(coords, n, out, read);
        if (kinds) std::fill(kinds, kinds + std::max(n, 0), std::uint8_t(PixelKind::exact));
        return;
      case InterpVariant::cache1: return run_line<false, false>(coords, n, out, read, kinds);
      case InterpVariant::cache2: return run_line<false, true>(coords, n, out, read, kinds);
    }
  }

  const InterpCounters& counters() const { return n_; }
  void reset_counters() { n_ = InterpCounters{}; }

 private:
  // One cache slot as the hardware holds it: the pixel, the tag, the valid bit.
  //   cache1: one slot per input column, tag = row & 1 (the y-offset bit).
  //   cache2: two slots per column, one per row parity (two block RAMs, even and odd input
  //           rows, each read and written once a clock), tag = row & 3.
  // The true row of each slot is the checker's (slot_row_, a parallel array): it is not
  // hardware, and only decides whether a taken pixel was an alias.
  struct Slot {
    std::uint8_t pix[C];
    std::uint8_t valid = 0;
    std::uint8_t tag = 0;
  };

  static constexpr unsigned kAll = 0xFu;  // corner masks: bit c for corner c (A..D)
  static constexpr unsigned bit(int corner) { return 1u << corner; }

  int clamp_x(int x) const { return std::min(std::max(x, 0), w_ - 1); }
  int clamp_y(int y) const { return std::min(std::max(y, 0), h_ - 1); }

  template <class Reader>
  void four_point_line(const Coord* coords, int n, std::uint8_t* out, Reader& read) {
    const int f = f_;
    const int fmask = (1 << f) - 1;
    for (int i = 0; i < n; ++i) {
      const int xi = coords[i].x >> f, yi = coords[i].y >> f;
      const int xf = coords[i].x & fmask, yf = coords[i].y & fmask;
      const int x0 = clamp_x(xi), x1 = clamp_x(xi + 1), y0 = clamp_y(yi), y1 = clamp_y(yi + 1);
      // The four reads, in the order A, B, C, D.
      const std::uint8_t* a = read(x0, y0);
      const std::uint8_t* b = read(x1, y0);
      const std::uint8_t* c = read(x0, y1);
      const std::uint8_t* d = read(x1, y1);
      for (int ch = 0; ch < C; ++ch) out[i * C + ch] = bilinear_genuine(a[ch], b[ch], c[ch], d[ch], xf, yf, f);
    }
    if (n > 0) {
      n_.framestore_reads += 4u * std::uint64_t(n);
      n_.output_pixels += std::uint64_t(n);
    }
  }

  // Which previous corner becomes which current corner, per scenario: kMoves[s][to] is the
  // previous corner that lands on `to`, or -1.  (Slot 0, the line start, keeps the
  // neighbourhood just loaded in blanking; it is never applied as a move.)
  static constexpr int kMoves[kScenarioSlots][4] = {
      {-1, -1, -1, -1}, {kA, kB, kC, kD}, {kB, -1, kD, -1}, {kC, kD, -1, -1},
      {-1, -1, kA, kB}, {kD, -1, -1, -1}, {-1, -1, kB, -1}, {-1, -1, -1, -1}};

  // Every move of a scenario shifts by the same number of corners (right: one to the left,
  // down: two, ...), so on a corner mask it is a shift plus the mask of corners that land.
  struct Move {
    std::uint8_t up = 0, down = 0;  // shift left by `up` corners, then right by `down`
    std::uint8_t lands = 0;         // corners that receive a previous corner
  };
  struct MoveTable {
    Move m[kScenarioSlots];
    constexpr MoveTable() : m() {
      for (int s = 0; s < kScenarioSlots; ++s)
        for (int to = 0; to < 4; ++to) {
          const int from = s == kScenarioLineStart ? to : kMoves[s][to];  // line start: keep all
          if (from < 0) continue;
          m[s].lands = std::uint8_t(m[s].lands | (1u << to));
          if (to > from) m[s].up = std::uint8_t(to - from);
          if (from > to) m[s].down = std::uint8_t(from - to);
        }
    }
  };
  static constexpr MoveTable kMoveTable{};
  static unsigned moved(unsigned mask, const Move& m) { return ((mask << m.up) >> m.down) & m.lands; }

  // Scenario from the step (dx, dy) of the integer position: dx in {0, 1} and dy in
  // {-1, 0, 1} are the six of Fig. 3, anything else a jump.  Indexed [min(dx, 2)][min(dy+1, 3)]
  // (as unsigned, so a negative step lands on 2 or 3 too): no branch.
  static constexpr std::uint8_t kScenarioOf[3][4] = {{4, 1, 3, kScenarioJump},
                                                     {6, 2, 5, kScenarioJump},
                                                     {kScenarioJump, kScenarioJump, kScenarioJump, kScenarioJump}};
  static int scenario_of(int dx, int dy) {
    const unsigned ux = std::min(unsigned(dx), 2u), uy = std::min(unsigned(dy) + 1u, 3u);
    return kScenarioOf[ux][uy];
  }

  // The frame-buffer read's target, by the mask of corners held: a missing right-column
  // pixel first, bottom-right before top-right (the bottom-right is what the cache keeps for
  // the next line), then the left column; with nothing missing, the bottom-right is read
  // again.  Both tables are packed in one word (2 and 4 bits per mask value), so the
  // lookup is a shift, not a memory access on the pixel-to-pixel dependency chain.
  static constexpr int fetch_target_of(unsigned held) {
    constexpr int order[4] = {kD, kB, kA, kC};
    for (int c : order)
      if (!(held & (1u << c))) return c;
    return kD;
  }
  static constexpr std::uint32_t kTargetOfHeld = [] {
    std::uint32_t t = 0;
    for (unsigned h = 0; h < 16; ++h) t |= std::uint32_t(fetch_target_of(h)) << (2 * h);
    return t;
  }();
  static constexpr std::uint64_t kHeldAfterRead = [] {
    std::uint64_t t = 0;
    for (unsigned h = 0; h < 16; ++h) t |= std::uint64_t(h | bit(fetch_target_of(h))) << (4 * h);
    return t;
  }();

  // The neighbourhood's pixels are kept where their input position puts them, in slot
  // (x & 1) + 2 (y & 1): a scenario's move then moves no pixel, only the held/taint masks
  // (corner c of the neighbourhood at (xi, yi) is slot c ^ parity(xi, yi)).  A fifth slot
  // takes the cache pixel when it is not taken, so that there is no branch.
  static constexpr int kNoSlot = 4;
  static unsigned parity(int xi, int yi) { return unsigned(xi & 1) | (unsigned(yi & 1) << 1); }

  // Counters of one line, in registers until the line ends.  Scenarios 1..7 are counted in
  // 16-bit fields of two words (flushed every kBlock pixels).
  static constexpr int kBlock = 0xFFFF;
  static constexpr std::uint64_t scen_field(int s, int word) {
    return s >= 1 && (s - 1) / 4 == word ? std::uint64_t(1) << (16 * ((s - 1) % 4)) : 0;
  }
  static constexpr std::uint64_t kScenLo[kScenarioSlots] = {scen_field(0, 0), scen_field(1, 0), scen_field(2, 0),
                                                            scen_field(3, 0), scen_field(4, 0), scen_field(5, 0),
                                                            scen_field(6, 0), scen_field(7, 0)};
  static constexpr std::uint64_t kScenHi[kScenarioSlots] = {scen_field(0, 1), scen_field(1, 1), scen_field(2, 1),
                                                            scen_field(3, 1), scen_field(4, 1), scen_field(5, 1),
                                                            scen_field(6, 1), scen_field(7, 1)};

  template <bool kPriming, bool kTwoRows, class Reader>
  void run_line(const Coord* coords, int n, std::uint8_t* out, Reader& read, std::uint8_t* kinds) {
    if (n <= 0) return;
    const int f = f_, one = 1 << f, fmask = one - 1;
    const int wmax = w_ - 1, hmax = h_ - 1;
    Slot* const slots = slot_.data();
    std::int32_t* const slot_rows = slot_row_.data();
    std::uint64_t alias = 0, writes = 0;

    alignas(16) std::uint8_t px[5][4] = {};
    // Horizontal (or, priming, vertical) blanking: load the first neighbourhood, A, B, C, D.
    int xp = coords[0].x >> f, yp = coords[0].y >> f;
    {
      const unsigned par = parity(xp, yp);
      const int x0 = std::clamp(xp, 0, wmax), x1 = std::clamp(xp + 1, 0, wmax);
      const int y0 = std::clamp(yp, 0, hmax), y1 = std::clamp(yp + 1, 0, hmax);
      std::memcpy(px[kA ^ par], read(x0, y0), C);
      std::memcpy(px[kB ^ par], read(x1, y0), C);
      std::memcpy(px[kC ^ par], read(x0, y1), C);
      std::memcpy(px[kD ^ par], read(x1, y1), C);
    }
    unsigned held = kAll;  // corners holding genuine frame-buffer pixels
    unsigned taint = 0;    // corners holding a pixel of the wrong row (cache alias)

    for (int b0 = 0; b0 < n; b0 += kBlock) {
      const int b1 = std::min(n, b0 + kBlock);
      std::uint64_t scen_lo = 0, scen_hi = 0;
      for (int i = b0; i < b1; ++i) {
        const int xi = coords[i].x >> f, yi = coords[i].y >> f;
        const int scen = i == 0 ? kScenarioLineStart : scenario_of(xi - xp, yi - yp);
        xp = xi;
        yp = yi;
        scen_lo += kScenLo[scen];
        scen_hi += kScenHi[scen];
        const Move& mv = kMoveTable.m[scen];
        held = moved(held, mv);
        taint = moved(taint, mv);
        const unsigned par = parity(xi, yi);

        // Cache read at the right column: a slot offers its pixel for one corner; it is
        // taken if that corner is not held.  A taken pixel whose true row differs is an
        // alias (counted, and the corner tainted until it is read again).
        const int col = std::clamp(xi + 1, 0, wmax);
        auto offer = [&](const Slot& s, std::int32_t true_row, int corner, int row, bool offered) {
          const bool take = offered && !(held & bit(corner));
          const bool wrong = take && row != true_row;
          held |= offered ? bit(corner) : 0u;
          taint |= wrong ? bit(corner) : 0u;
          alias += wrong;
          std::memcpy(px[take ? int(unsigned(corner) ^ par) : kNoSlot], s.pix, C);
        };
        if constexpr (!kTwoRows) {
          // cache1: the y-offset bit has the parity of yi -> top-right, else bottom-right.
          const Slot& s = slots[col];
          const int odd = (s.tag ^ yi) & 1;
          offer(s, slot_rows[col], kB + 2 * odd, yi + odd, s.valid);
        } else {
          // cache2: the 2-bit tag tells rows yi-1 .. yi+2 apart; the slot of yi's parity can
          // only offer row yi (top-right), the other only row yi+1 (bottom-right).
          const int sb = 2 * col + (yi & 1), sd = 2 * col + ((yi + 1) & 1);
          offer(slots[sb], slot_rows[sb], kB, yi, slots[sb].valid && slots[sb].tag == (yi & 3));
          offer(slots[sd], slot_rows[sd], kD, yi + 1, slots[sd].valid && slots[sd].tag == ((yi + 1) & 3));
        }

        // The one frame-buffer read.
        const int target = int((kTargetOfHeld >> (2 * held)) & 3u);
        held = unsigned(kHeldAfterRead >> (4 * held)) & kAll;
        taint &= ~bit(target);
        std::memcpy(px[unsigned(target) ^ par],
                    read(std::clamp(xi + (target & 1), 0, wmax), std::clamp(yi + (target >> 1), 0, hmax)), C);

        if (!kPriming) {
          const int xf = coords[i].x & fmask, yf = coords[i].y & fmask;
          std::uint8_t* o = out + std::size_t(i) * C;
          PixelKind kind;
          if (held == kAll) {
            // Bilinear on the slots in their own order: with the fraction mirrored where the
            // parity is odd it is the same sum of the same products.
            const int sxf = par & 1 ? one - xf : xf, syf = par & 2 ? one - yf : yf;
            for (int ch = 0; ch < C; ++ch) o[ch] = bilinear_genuine(px[0][ch], px[1][ch], px[2][ch], px[3][ch], sxf, syf, f);
            kind = taint ? PixelKind::alias : PixelKind::exact;
          } else {
            kind = estimate(px, par, held, target, xf, yf, o);
            if (kind == PixelKind::three_point) {
              ++n_.three_point_pixels;
              ++n_.three_point_by_scenario[std::size_t(scen)];
            } else {
              ++n_.degraded_pixels;
            }
          }
          if (kinds) kinds[i] = std::uint8_t(kind);
        }

        // Write back: cache1 keeps the bottom-right pixel (the paper's choice: the likeliest
        // to be needed by the next line); cache2 keeps both right-column pixels, each in the
        // slot of its row parity.
        auto put = [&](int si, int corner, int row, int tag_mask) {
          std::memcpy(slots[si].pix, px[unsigned(corner) ^ par], C);
          slots[si].tag = std::uint8_t(row & tag_mask);
          slots[si].valid = 1;
          slot_rows[si] = row;
        };
        if constexpr (!kTwoRows) {
          if (held & bit(kD)) put(col, kD, yi + 1, 1);
          writes += (held >> kD) & 1u;
        } else {
          if (held & bit(kB)) put(2 * col + (yi & 1), kB, yi, 3);
          if (held & bit(kD)) put(2 * col + ((yi + 1) & 1), kD, yi + 1, 3);
          writes += (held & (bit(kB) | bit(kD))) != 0;
        }
      }
      if (!kPriming)
        for (int s = 1; s < kScenarioSlots; ++s)
          n_.scenario[std::size_t(s)] += ((s <= 4 ? scen_lo : scen_hi) >> (16 * ((s - 1) % 4))) & 0xFFFFu;
    }

    // One active read a pixel and one cache read a pixel, by construction.
    (kPriming ? n_.priming_reads : n_.blanking_reads) += 4;
    (kPriming ? n_.priming_reads : n_.framestore_reads) += std::uint64_t(n);
    n_.cache_reads += std::uint64_t(n);
    n_.cache_writes += writes;
    n_.cache_alias_errors += alias;
    if (!kPriming) {
      n_.output_pixels += std::uint64_t(n);
      n_.scenario[kScenarioLineStart] += 1;
    }
  }

  // The rare pixel with corners missing: one is estimated by the planar patch
  // (three-point interpolation), more are replaced by the one just read (degraded).
  // Writes the C output bytes; the estimates are not kept (the corners stay unheld).
  PixelKind estimate(const std::uint8_t (*px)[4], unsigned par, unsigned held, int target, int xf, int yf,
                     std::uint8_t* o) const {
    const unsigned missing = ~held & kAll;
    const bool three_point = (missing & (missing - 1)) == 0;
    for (int ch = 0; ch < C; ++ch) {
      int v[4];
      for (int c = 0; c < 4; ++c) v[c] = px[unsigned(c) ^ par][ch];
      if (three_point) {
        const int m = __builtin_ctz(missing);
        v[m] = planar_estimate(m, v);
      } else {
        for (int c = 0; c < 4; ++c)
          if (missing & bit(c)) v[c] = v[target];
      }
      o[ch] = bilinear(v[kA], v[kB], v[kC], v[kD], xf, yf, f_);
    }
    return three_point ? PixelKind::three_point : PixelKind::degraded;
  }

  InterpVariant variant_;
  int w_, h_, f_;
  std::vector<Slot> slot_;
  std::vector<std::int32_t> slot_row_;  // checker: the true row of each slot
  InterpCounters n_;
};

}  // namespace lensvp::core
