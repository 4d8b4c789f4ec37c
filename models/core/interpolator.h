// Bilinear interpolators fed by a single-port frame buffer (Gribbon & Bailey 2004).
//
//   four    reference: all four neighbours read from the frame buffer, four reads a pixel.
//   cache1  the paper's streaming interpolator: one frame-buffer read a pixel; the rest from
//           the previous neighbourhood and a one-row cache (one entry per input column:
//           pixel + y-offset bit).  The bottom-right pixel of each neighbourhood is written
//           back.  A corner that cannot be had is estimated by the planar patch
//           (three-point interpolation).
//   cache2  the two-row cache the paper proposes (per column one slot per row parity, a
//           2-bit row tag) with a look-ahead fetch unit: every neighbour is fetched before it
//           is needed, so no pixel is ever estimated (LookaheadInterpolator,
//           lookahead_interpolator.h, explains why look-ahead is needed).
//
// What follows about scan order describes four and cache1; cache2's fetches run on its own
// schedule (a 16-clock lead in horizontal blanking, then at most one read a clock).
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
// C bytes of pixel (x, y), coordinates already clamped to the image; a row's pixels are
// contiguous (pixel (x, y) at read(0, y) + x·C).
#pragma once

#include <algorithm>
#include <array>
#include <memory>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "bilinear.h"
#include "four_point_row.h"
#include "lookahead_interpolator.h"
#include "mapping.h"
#include "plan_coordinates.h"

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
  std::uint64_t lookahead_stalls = 0;    // cache2: clocks the interpolator waited for a fetch

  InterpCounters& operator+=(const InterpCounters& o);
  InterpCounters& operator-=(const InterpCounters& o);
  double framestore_reads_per_pixel() const {
    return output_pixels ? double(framestore_reads) / double(output_pixels) : 0.0;
  }
};

// Storage a cache variant needs, for block-RAM sizing: entries × bits.
struct CacheGeometry {
  int entries = 0;
  int bits_per_entry = 0;
};

// Where a value the one-row machine holds came from: the frame-buffer read that fetched it
// (the plan's symbolic machine holds these instead of pixels).
struct PixelSource {
  std::uint32_t off = 0;  // y·W + x of the pixel read
  std::int32_t line = 0;  // the line of the frame whose reads fetched it (-1: the priming pass)
};

// What the frame plan did (cache1; see "The frame plan" in README.md).
struct PlanStats {
  std::uint64_t frames_built = 0;     // frames whose symbolic run made the plan
  std::uint64_t frames_replayed = 0;  // frames that started from the plan
  std::uint64_t lines_replayed = 0;   // lines made from the plan (gather + blend)
  std::uint64_t lines_general = 0;    // lines of replayed frames run through the machine
  std::uint64_t materialised = 0;     // times the machine's cache was rebuilt from the plan
  std::uint64_t captures = 0;         // caches valued before data they came from changed
  std::uint64_t epochs = 0;           // frame-buffer changes met in replayed frames
};

template <int C>
class Interpolator {
 public:
  static_assert(C >= 1 && C <= 4, "1..4 channels of 8 bits");

  Interpolator(InterpVariant variant, int width, int height, int frac_bits)
      : variant_(variant), w_(width), h_(height), f_(frac_bits), plan_coords_(width, height) {
    if (width < 2 || height < 2) throw std::invalid_argument("interpolator needs an image of at least 2x2");
    if (frac_bits < 1 || frac_bits > 10) throw std::invalid_argument("fraction bits must be 1..10");
    if (variant == InterpVariant::cache1) slot_.resize(std::size_t(width));
    if (variant == InterpVariant::cache2) la_ = std::make_unique<LookaheadInterpolator<C>>(width, height, frac_bits);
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
    if (la_) return la_->begin_frame();
    for (auto& s : slot_) s.rowv = 0;
    mode_ = Mode::general;
    line_no_ = -1;
    frame_rows_ok_ = false;
  }

  // First row of coordinates sent once more before the frame (outputs dropped).
  template <class Reader>
  void prime(const Coord* coords, int n, Reader& read) {
    if (la_) {
      const std::uint64_t before = la_->stats().priming_fetches;
      la_->prime(coords, n, read);
      line_ = {0, la_->stats().priming_fetches - before, 0};
      return sync_lookahead();
    }
    if (variant_ != InterpVariant::four) plan_prime(coords, n, read);
    line_ = {0, std::uint64_t(std::max(n, 0)) + 4, 0};
  }

  // One output scanline: n coordinates in, n pixels (C bytes each) out.
  // `kinds`, if given, receives a PixelKind per pixel.
  template <class Reader>
  void scanline(const Coord* coords, int n, std::uint8_t* out, Reader& read, std::uint8_t* kinds = nullptr) {
    const std::uint64_t pixels = std::uint64_t(std::max(n, 0));
    if (la_) {  // cache2: every neighbour fetched ahead, never an estimate
      la_->scanline(coords, n, out, read);
      if (kinds) std::fill(kinds, kinds + pixels, std::uint8_t(PixelKind::exact));
      line_ = la_->last_line();
      return sync_lookahead();
    }
    line_ = affine_timing(pace_, pixels);
    if (variant_ == InterpVariant::four) {
      if (f_ == kCommonF) four_point_line<kCommonF>(coords, n, out, read);
      else four_point_line<0>(coords, n, out, read);
      if (kinds) std::fill(kinds, kinds + std::max(n, 0), std::uint8_t(PixelKind::exact));
      return;
    }
    plan_scanline(coords, n, out, read, kinds);
  }

  const InterpCounters& counters() const { return n_; }
  void reset_counters() {
    n_ = InterpCounters{};
    if (la_) {
      la_ = std::make_unique<LookaheadInterpolator<C>>(w_, h_, f_);
      la_->set_pacing(int(pace_));
      la_->set_plan(plan_on_);
    }
  }
  // Clocks of the last scanline (or priming pass): lead before pixel 0, total, stalls, and
  // when each pixel entered the interpolator.
  const LineTiming& last_line() const { return line_; }
  // Clocks per pixel slot (lookahead_interpolator.h, LineTiming): 1, the default, runs as fast
  // as the reads allow; N paces the unit to a display clocked at the core clock / N.
  void set_pacing(int clocks_per_pixel) {
    pace_ = std::uint64_t(std::max(clocks_per_pixel, 1));
    if (la_) la_->set_pacing(clocks_per_pixel);
  }
  int pacing() const { return int(pace_); }
  // The timing a scanline would have (a line the hardware drops, for its demand): counters
  // and the last line's output are not touched (cache2 runs its look-ahead on it).
  template <class Reader>
  LineTiming timing_of(const Coord* coords, int n, Reader& read) {
    if (la_) return la_->timing_of(coords, n, read);
    return affine_timing(pace_, std::uint64_t(std::max(n, 0)));
  }
  // The last scanline's timing had it been paced at N clocks a pixel (nothing else changes).
  LineTiming timing_at(int clocks_per_pixel, int n) {
    if (la_) return la_->timing_at(clocks_per_pixel, n);
    return affine_timing(std::uint64_t(std::max(clocks_per_pixel, 1)), std::uint64_t(std::max(n, 0)));
  }

  // cache1 runs its steady pixels in a loop of their own (steady_run); off, every pixel
  // goes through the one general loop.  The results are the same bit for bit (a test
  // holds the two against each other); only the speed differs.
  void set_steady_loop(bool on) { steady_loop_ = on; }

  // cache1's frame plan (README.md, "The frame plan"): on, a frame whose coordinates are the
  // last frame's is made from the plan built on that frame (gather + blend); off, every frame
  // runs through the machine.  Same bits, kinds and counters either way (tested).
  void set_plan(bool on) {
    plan_on_ = on;
    if (la_) la_->set_plan(on);
  }
  // The caller keeps the frame's coordinates at `frame` (row r at frame + r·W, the priming
  // pass row 0), unchanged while `id` is the same, and passes every row by its place there:
  // the plan then keeps no copy of the coordinates and knows a row by its place and the id
  // instead of comparing it.  Given before prime; id 0: not given (rows are compared).
  void set_coordinate_frame(const Coord* frame, std::uint64_t id) {
    if (la_) la_->set_coordinate_frame(frame, id);
    plan_coords_.set_frame(frame, id);
  }
  PlanStats plan_stats() const {
    if (!la_) return ps_;
    PlanStats s;  // cache2 counts its replayed lines only
    s.lines_replayed = la_->lines_replayed();
    return s;
  }
  // Frees the plan and its coordinates (a run that ends; the next frames build them again).
  void release_plan() {
    if (la_) la_->release_plan();
    plan_.reset();
    plan_coords_.release();
    std::vector<Word>().swap(captured_);
    std::vector<std::int32_t>().swap(captured_rowv_);
    begin_frame();
  }
  // The plan's contract: while a frame is made from the plan, the pixels behind a reader it
  // has used in this frame (its row 0 at `base`) must not change, except after this call
  // (a frame buffer about to be written: the plan values the cache while the data is intact,
  // and takes the data from the next line on as new).  A reader whose base differs from the last
  // line's is new data (a bank swap); the old one must then still be readable as it was.
  void source_will_change(const std::uint8_t* base) {
    if (la_) return la_->source_will_change(base);
    if (mode_ != Mode::replay) return;  // the machine holds its own values
    // Values read from it since the last capture may still be needed: the cache as it
    // stands before the next line is valued now (W words, not a copy of the frame).
    bool needed = false;
    for (std::size_t i = 0; i < epochs_.size(); ++i) {
      const int end = i + 1 < epochs_.size() ? epochs_[i + 1].start : line_no_;
      needed = needed || (epochs_[i].base == base && end > capture_line_);
    }
    if (needed) capture(line_no_);
    if (!epochs_.empty() && epochs_.back().base == base) new_epoch_pending_ = true;
  }


 private:
  // The hot loops are compiled once more for the default 8 fraction bits (shifts by a
  // constant); kF = 0 takes f_ at run time.
  static constexpr int kCommonF = 8;

  // A pixel as one word: channel ch in bits 8ch..8ch+7.  The cache and the neighbourhood
  // hold words, not byte arrays: a store of a char type may alias anything, and the
  // compiler would then reload the frame buffer's pointers for every read.  (Built with
  // shifts, not memcpy: a word assembled in memory from narrower stores stalls the load.)
  using Word = std::uint32_t;
  static Word load_pixel(const std::uint8_t* p) {
    Word w = 0;
    for (int ch = 0; ch < C; ++ch) w |= Word(p[ch]) << (8 * ch);
    return w;
  }
  static int channel(Word w, int ch) { return int((w >> (8 * ch)) & 0xFFu); }

  // One cache slot: what the hardware holds (the pixel, the tag, the valid bit) and the
  // checker's record of the true row, which is not hardware and only decides whether a
  // taken pixel was an alias.
  // One slot per input column, tag = row & 1 (the y-offset bit).  (cache2 has its own
  // engine, LookaheadInterpolator.)
  // Packed as two words (two stores a write-back, not four): rowv = 2·row + valid, so
  // valid = rowv & 1 and the tag, row & 1, is bit 1 (the hardware's two bits are the low
  // bits of the checker's row).  V is the pixel (Word), or for the plan's symbolic machine
  // the read it came from (PixelSource).
  template <class V>
  struct SlotT {
    V pix{};
    std::int32_t rowv = 0;  // 2·row + valid; row is the checker's
    int valid() const { return rowv & 1; }
    int tag() const { return (rowv >> 1) & 1; }
    int row() const { return rowv >> 1; }
  };
  using Slot = SlotT<Word>;
  using SymSlot = SlotT<PixelSource>;

  // The symbolic frame buffer: a read yields where it read, on which line.
  struct SymReader {
    int line;
  };
  template <class V>
  static constexpr bool kSymbolic = std::is_same_v<V, PixelSource>;
  template <class V, class Reader>
  V fetch(Reader& read, int x, int y) const {
    if constexpr (kSymbolic<V>) return PixelSource{std::uint32_t(y) * std::uint32_t(w_) + std::uint32_t(x), read.line};
    else return load_pixel(read(x, y));
  }

  // What the symbolic machine records of one output pixel: the corners it holds (A..D),
  // which are held (genuine or aliased; the rest estimated), its kind, and the corner the
  // pixel's read went to.
  struct PixelRecord {
    PixelSource corner[4];
    std::uint8_t kind, held, target;
  };

  static constexpr unsigned kAll = 0xFu;  // corner masks: bit c for corner c (A..D)
  static constexpr unsigned bit(int corner) { return 1u << corner; }

  // Counters of one line, kept locally until the line ends.
  struct LineCounts {
    std::uint64_t alias = 0, writes = 0, three_point = 0, degraded = 0;
    std::int64_t slow_dx = 0;                     // x steps of the slow pixels
    std::uint64_t scenario[kScenarioSlots] = {};  // slow pixels by scenario
    std::uint64_t three_point_by_scenario[kScenarioSlots] = {};
  };

  template <int kF, class Reader>
  void four_point_line(const Coord* coords, int n, std::uint8_t* out, Reader& read) {
    const int f = kF ? kF : f_;
    const int fmask = (1 << f) - 1, wmax = w_ - 1, hmax = h_ - 1;
    for (int i = 0; i < n; ++i) {
      const int xi = coords[i].x >> f, yi = coords[i].y >> f;
      const int xf = coords[i].x & fmask, yf = coords[i].y & fmask;
      const int x0 = std::clamp(xi, 0, wmax), x1 = std::clamp(xi + 1, 0, wmax);
      const int y0 = std::clamp(yi, 0, hmax), y1 = std::clamp(yi + 1, 0, hmax);
      // The four reads, in the order A, B, C, D.
      const Word a = load_pixel(read(x0, y0));
      const Word b = load_pixel(read(x1, y0));
      const Word c = load_pixel(read(x0, y1));
      const Word d = load_pixel(read(x1, y1));
      blend(a, b, c, d, xf, yf, f, out + std::size_t(i) * C);
    }
    if (n > 0) {
      n_.framestore_reads += 4u * std::uint64_t(n);
      n_.output_pixels += std::uint64_t(n);
    }
  }

  // The machine on its own slots and counters: real (V = Word, a frame-buffer Reader) or
  // symbolic (V = PixelSource, a SymReader, `rec` receiving each pixel's record).
  template <bool kPriming, class V, class Reader>
  void cache_line(SlotT<V>* slots, InterpCounters& nc, const Coord* coords, int n, std::uint8_t* out, Reader& read,
                  std::uint8_t* kinds, PixelRecord* rec = nullptr) {
    if (f_ == kCommonF) run_line<kPriming, kCommonF>(slots, nc, coords, n, out, read, kinds, rec);
    else run_line<kPriming, 0>(slots, nc, coords, n, out, read, kinds, rec);
  }

  // Output pixel from the four corners (genuine pixels).
  static void blend(Word a, Word b, Word c, Word d, int xf, int yf, int f, std::uint8_t* o) {
    bilinear_genuine_px<C>(a, b, c, d, xf, yf, f, o);
  }

  template <class V>
  static void put(SlotT<V>& s, V pix, int row) {
    s.pix = pix;
    s.rowv = row * 2 + 1;
  }

  // One line through the streaming interpolator.  The loop is the steady state: all four
  // corners held and genuine, a step of one pixel right (A and C become the previous B
  // and D; the cache gives one right-column pixel, the read the other) or none (nothing to
  // take; the read repeats the bottom-right), and the neighbourhood inside the image (no
  // clamping).  The neighbourhood is then four words in registers, and the fast path one
  // straight sequence for both steps (selects, no moves through memory).  Every other
  // pixel goes through slow_step, the general machine.  Output pixels and kinds are
  // collected per block in local buffers (their byte stores then cannot alias the reader's
  // state).  The symbolic machine runs this same code (no steady_run, no arithmetic).
  static constexpr int kBlock = 128;
  template <bool kPriming, int kF, class V, class Reader>
  void run_line(SlotT<V>* const slots, InterpCounters& nc, const Coord* coords, int n, std::uint8_t* out,
                Reader& read, std::uint8_t* kinds, PixelRecord* rec) {
    constexpr bool kSym = kSymbolic<V>;
    if (n <= 0) return;
    const int f = kF ? kF : f_, fmask = (1 << f) - 1;
    const unsigned wmax = unsigned(w_ - 1), hmax = unsigned(h_ - 1);
    LineCounts cnt;
    std::uint8_t obuf[kBlock * C], kbuf[kBlock];

    // Horizontal (or, priming, vertical) blanking: load the first neighbourhood, A, B, C, D.
    const int x0 = coords[0].x >> f, y0 = coords[0].y >> f;
    V nb[4];
    {
      const int xa = std::clamp(x0, 0, w_ - 1), xb = std::clamp(x0 + 1, 0, w_ - 1);
      const int ya = std::clamp(y0, 0, h_ - 1), yc = std::clamp(y0 + 1, 0, h_ - 1);
      nb[kA] = fetch<V>(read, xa, ya);
      nb[kB] = fetch<V>(read, xb, ya);
      nb[kC] = fetch<V>(read, xa, yc);
      nb[kD] = fetch<V>(read, xb, yc);
    }
    V a = nb[kA], b = nb[kB], c = nb[kC], d = nb[kD];
    // The first pixel keeps that neighbourhood, as scenario 1 does: it runs as one, and is
    // counted as scenario 0 at the end.
    bool steady = true;
    unsigned held = kAll;  // corners holding genuine frame-buffer pixels (outside the steady state)
    unsigned taint = 0;    // corners holding a pixel of the wrong row (cache alias)
    int xp = x0, yp = y0;

    for (int b0 = 0; b0 < n; b0 += kBlock) {
      const int len = std::min(kBlock, n - b0);
      const Coord* const q = coords + b0;
      for (int j = 0; j < len; ++j) {
        if constexpr (!kSym) {
          if (steady && !kPriming && steady_loop_) {
            // Steady pixels in a tight loop of their own (few live values, no bookkeeping
            // but the slot), up to the first pixel that needs the general machine.
            const int run = steady_run<kF>(slots, q + j, len - j, a, b, c, d, xp, yp, obuf + j * C, read);
            if (kinds) std::memset(kbuf + j, std::uint8_t(PixelKind::exact), std::size_t(run));
            j += run;
            if (j == len) break;
          }
        }
        const int xi = q[j].x >> f, yi = q[j].y >> f;
        const int dx = xi - xp, dy = yi - yp;
        xp = xi;
        yp = yi;
        // Right column (the cache's) xi + 1 and bottom row yi + 1 inside the image.
        const bool inside = unsigned(xi + 1) <= wmax && unsigned(yi) < hmax;
        if (steady && dy == 0 && unsigned(dx) <= 1 && inside) {
          const int col = xi + 1;
          // cache1: the y-offset bit has the parity of yi -> top-right, else bottom-right.
          SlotT<V>& s = slots[col];
          const int rowv = s.rowv;
          if (dx <= (rowv & 1)) {
            const int odd = ((rowv >> 1) ^ yi) & 1;  // the slot holds row yi + 1: it gives D
            const V v = fetch<V>(read, col, yi + 1 - (dx & odd));
            const bool wrong = (dx != 0) & (yi + odd != (rowv >> 1));
            const bool right = dx != 0;
            const V top = odd ? v : s.pix, bottom = odd ? s.pix : v;  // on a step right
            a = right ? b : a;
            c = right ? d : c;
            b = right ? top : b;
            d = right ? bottom : v;
            if (wrong) {
              ++cnt.alias;  // the hardware takes a pixel of another row
              taint = odd ? bit(kD) : bit(kB);
              steady = false;
            }
            put(s, d, yi + 1);
            if (!kPriming) {
              const PixelKind kind = steady ? PixelKind::exact : PixelKind::alias;
              if constexpr (kSym) {
                if (rec) rec[b0 + j] = PixelRecord{{a, b, c, d}, std::uint8_t(kind), std::uint8_t(kAll), 0};
              } else {
                blend(a, b, c, d, q[j].x & fmask, q[j].y & fmask, f, obuf + j * C);
                if (kinds) kbuf[j] = std::uint8_t(kind);
              }
            }
            continue;
          }
        }
        nb[kA] = a, nb[kB] = b, nb[kC] = c, nb[kD] = d;
        const PixelKind kind = slow_step<kPriming>(slots, nb, held, taint, cnt, q[j], xi, yi, dx, dy, obuf + j * C,
                                                   read, rec ? rec + b0 + j : nullptr);
        kbuf[j] = std::uint8_t(kind);
        steady = held == kAll && taint == 0;
        a = nb[kA], b = nb[kB], c = nb[kC], d = nb[kD];
      }
      if constexpr (!kSym) {
        if (!kPriming) {
          std::memcpy(out + std::size_t(b0) * C, obuf, std::size_t(len) * C);
          if (kinds) std::memcpy(kinds + b0, kbuf, std::size_t(len));
        }
      }
    }

    // The fast pixels step 0 or 1 to the right: those steps are the line's x travel less
    // the slow pixels' steps, and every fast pixel writes back.
    std::uint64_t slow = 0;
    for (auto s : cnt.scenario) slow += s;
    const std::uint64_t fast = std::uint64_t(n) - slow;
    const std::uint64_t fast_right = std::uint64_t(std::int64_t(xp) - x0 - cnt.slow_dx);
    // One active read a pixel and one cache read a pixel, by construction.
    (kPriming ? nc.priming_reads : nc.blanking_reads) += 4;
    (kPriming ? nc.priming_reads : nc.framestore_reads) += std::uint64_t(n);
    nc.cache_reads += std::uint64_t(n);
    nc.cache_writes += fast + cnt.writes;
    nc.cache_alias_errors += cnt.alias;
    if (!kPriming) {
      nc.output_pixels += std::uint64_t(n);
      for (int s = 0; s < kScenarioSlots; ++s) {
        nc.scenario[std::size_t(s)] += cnt.scenario[s];
        nc.three_point_by_scenario[std::size_t(s)] += cnt.three_point_by_scenario[s];
      }
      nc.scenario[2] += fast_right;
      nc.scenario[1] += fast - fast_right;
      nc.scenario[1] -= 1;                    // the line start ran as scenario 1 (fast or slow) ...
      nc.scenario[kScenarioLineStart] += 1;   // ... and is counted here
      nc.three_point_pixels += cnt.three_point;
      nc.degraded_pixels += cnt.degraded;
    }
  }

  // The steady state's loop (what the first branch of run_line's pixel loop does, for
  // every pixel it would take without an alias): on the row yp of the held neighbourhood
  // a..d, steps of 0 or 1 to the right, inside the image, a valid slot of the right row on
  // every step right.  Consumes pixels from q while they qualify and returns how many,
  // having written their outputs to o.  The first that does not qualify is left to the
  // caller (a slot of the wrong row included: the caller counts the alias).
  template <int kF, class Reader>
  int steady_run(Slot* const slots, const Coord* q, int len, Word& a, Word& b, Word& c, Word& d, int& xp, int yp,
                 std::uint8_t* o, Reader& read) {
    const int f = kF ? kF : f_, fmask = (1 << f) - 1;
    const unsigned wmax = unsigned(w_ - 1);
    if (unsigned(yp) >= unsigned(h_ - 1)) return 0;
    const int row_rowv = 2 * (yp + 1) + 1;  // a slot written back on this row: row yp + 1, valid
    // The run stays on rows yp and yp + 1: their pixels addressed from the row starts (a
    // Reader's rows are contiguous), so the loop holds two pointers, not the reader.
    const std::uint8_t* const row_top = read(0, yp);
    const std::uint8_t* const row_bottom = read(0, yp + 1);
    Word wa = a, wb = b, wc = c, wd = d;
    int x = xp, j = 0;
    for (; j < len; ++j) {
      const int xi = q[j].x >> f, dx = xi - x;
      if ((q[j].y >> f) != yp || unsigned(dx) > 1 || unsigned(xi + 1) > wmax) break;
      Slot& s = slots[xi + 1];
      if (dx) {
        const int rowv = s.rowv, odd = ((rowv >> 1) ^ yp) & 1;
        // Valid, and its row is the one its tag claims (yp + odd): no alias.
        if (!(rowv & 1) || (rowv >> 1) != yp + odd) break;
        const Word v = load_pixel((odd ? row_top : row_bottom) + std::size_t(xi + 1) * C);
        wa = wb;
        wc = wd;
        wb = odd ? v : s.pix;
        wd = odd ? s.pix : v;
      } else {
        wd = load_pixel(row_bottom + std::size_t(xi + 1) * C);
      }
      s.pix = wd;
      s.rowv = row_rowv;
      x = xi;
      blend(wa, wb, wc, wd, q[j].x & fmask, q[j].y & fmask, f, o + j * C);
    }
    a = wa, b = wb, c = wc, d = wd;
    xp = x;
    return j;
  }

  // Which previous corner becomes which current corner, per scenario: kMoves[s][to] is the
  // previous corner that lands on `to`, or -1.  (The line start never moves: see run_line.)
  static constexpr int kMoves[kScenarioSlots][4] = {
      {-1, -1, -1, -1}, {kA, kB, kC, kD}, {kB, -1, kD, -1}, {kC, kD, -1, -1},
      {-1, -1, kA, kB}, {kD, -1, -1, -1}, {-1, -1, kB, -1}, {-1, -1, -1, -1}};

  // A corner mask after a scenario's move, for every scenario and mask.
  struct MoveTable {
    std::uint8_t moved[kScenarioSlots][16];
    constexpr MoveTable() : moved() {
      for (int s = 0; s < kScenarioSlots; ++s)
        for (unsigned mask = 0; mask < 16; ++mask)
          for (int to = 0; to < 4; ++to)
            if (kMoves[s][to] >= 0 && (mask >> kMoves[s][to]) & 1u)
              moved[s][mask] = std::uint8_t(moved[s][mask] | (1u << to));
    }
  };
  static constexpr MoveTable kMoveTable{};

  // Scenario from the step (dx, dy) of the integer position: dx in {0, 1} and dy in
  // {-1, 0, 1} are the six of Fig. 3, anything else a jump.  Indexed [min(dx, 2)][min(dy+1, 3)]
  // (as unsigned, so a negative step lands on 2 or 3 too).
  static constexpr std::uint8_t kScenarioOf[3][4] = {{4, 1, 3, kScenarioJump},
                                                     {6, 2, 5, kScenarioJump},
                                                     {kScenarioJump, kScenarioJump, kScenarioJump, kScenarioJump}};
  static int scenario_of(int dx, int dy) {
    return kScenarioOf[std::min(unsigned(dx), 2u)][std::min(unsigned(dy) + 1u, 3u)];
  }

  // The frame-buffer read's target, by the corners held: a missing right-column pixel
  // first, bottom-right before top-right (the bottom-right is what the cache keeps for the
  // next line), then the left column; with nothing missing, the bottom-right is read again.
  static constexpr int fetch_target(unsigned held) {
    constexpr int order[4] = {kD, kB, kA, kC};
    for (int c : order)
      if (!(held & bit(c))) return c;
    return kD;
  }

  // The kind of a pixel with corners missing (what estimate returns).
  static PixelKind estimate_kind(unsigned held) {
    const unsigned missing = ~held & kAll;
    return (missing & (missing - 1)) == 0 ? PixelKind::three_point : PixelKind::degraded;
  }

  // The general machine, for one pixel outside the steady state (never the first of a
  // line), on the neighbourhood nb (corners A..D; a corner not held has no meaningful
  // value).  Writes the C output bytes to o (symbolic: the record to rec) and returns the
  // pixel's kind.
  template <bool kPriming, class V, class Reader>
  [[gnu::always_inline]] inline PixelKind slow_step(SlotT<V>* const slots, V (&nb)[4], unsigned& held,
                                                    unsigned& taint, LineCounts& cnt, const Coord& q, int xi, int yi,
                                                    int dx, int dy, std::uint8_t* o, Reader& read, PixelRecord* rec) {
    const int col = std::clamp(xi + 1, 0, w_ - 1);  // the cache is read at the right column
    const int scen = scenario_of(dx, dy);
    ++cnt.scenario[scen];
    cnt.slow_dx += dx;
    {
      V moved[4] = {};
      for (int to = 0; to < 4; ++to)
        if (kMoves[scen][to] >= 0) moved[to] = nb[kMoves[scen][to]];
      for (int to = 0; to < 4; ++to) nb[to] = moved[to];
    }
    held = kMoveTable.moved[scen][held];
    taint = kMoveTable.moved[scen][taint];

    // Cache read: a slot offers its pixel for one corner; it is taken if that corner is not
    // held.  A taken pixel whose true row differs is an alias (counted, and the corner
    // tainted until it is read again).
    auto offer = [&](const SlotT<V>& s, int corner, int row, bool offered) {
      if (!offered || (held & bit(corner))) return;
      if (row != s.row()) {
        ++cnt.alias;  // the hardware takes a pixel of another row
        taint |= bit(corner);
      }
      nb[corner] = s.pix;
      held |= bit(corner);
    };
    // cache1: the y-offset bit has the parity of yi -> top-right, else bottom-right.
    const SlotT<V>& s = slots[col];
    const int odd = (s.tag() ^ yi) & 1;
    offer(s, kB + 2 * odd, yi + odd, s.valid());

    // The one frame-buffer read.
    const int target = fetch_target(held);
    held |= bit(target);
    taint &= ~bit(target);
    nb[target] = fetch<V>(read, std::clamp(xi + (target & 1), 0, w_ - 1), std::clamp(yi + (target >> 1), 0, h_ - 1));

    PixelKind kind = taint ? PixelKind::alias : PixelKind::exact;
    if (!kPriming) {
      const int fmask = (1 << f_) - 1, xf = q.x & fmask, yf = q.y & fmask;
      if (held == kAll) {
        if constexpr (!kSymbolic<V>) blend(nb[kA], nb[kB], nb[kC], nb[kD], xf, yf, f_, o);
      } else {
        if constexpr (kSymbolic<V>) kind = estimate_kind(held);
        else kind = estimate(nb, held, target, xf, yf, o);
        if (kind == PixelKind::three_point) {
          ++cnt.three_point;
          ++cnt.three_point_by_scenario[scen];
        } else {
          ++cnt.degraded;
        }
      }
      if constexpr (kSymbolic<V>) {
        if (rec)
          *rec = PixelRecord{{nb[kA], nb[kB], nb[kC], nb[kD]}, std::uint8_t(kind), std::uint8_t(held),
                             std::uint8_t(target)};
      }
    }

    // Write back the bottom-right pixel (the paper's choice: the likeliest to be needed by
    // the next line).
    const bool wrote = held & bit(kD);
    if (wrote) put(slots[col], nb[kD], yi + 1);
    cnt.writes += wrote;
    return kind;
  }

  // A pixel with corners missing: one is estimated by the planar patch (three-point
  // interpolation), more are replaced by the one just read (degraded).  Writes the C
  // output bytes; the estimates are not kept (the corners stay unheld).
  PixelKind estimate(const Word (&nb)[4], unsigned held, int target, int xf, int yf, std::uint8_t* o) const {
    const unsigned missing = ~held & kAll;
    const bool three_point = (missing & (missing - 1)) == 0;
    for (int ch = 0; ch < C; ++ch) {
      int v[4];
      for (int c = 0; c < 4; ++c) v[c] = channel(nb[c], ch);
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

  // ---- The frame plan (cache1) ----------------------------------------------------------
  //
  // Which read supplies each corner, whether a slot aliases, whether a corner is missing,
  // and every counter depend on the coordinates alone.  A mapping's first frame (build_now)
  // runs the symbolic machine beside the real one and records, per line, the
  // pixels that are not a plain four-point blend of their clamped 2×2 neighbourhood (the
  // exceptions: aliased, estimated, or a corner from another address), the line's counters,
  // and the oldest read any of its pixels uses.  Every later frame with those coordinates is
  // made from the plan: the line's four-point blend from the current frame buffer, the
  // exceptions patched from their recorded reads, the counters added.  A value read on an
  // earlier line from other data (a bank swap since: a new epoch) is not in the current
  // buffer: lines using such values run the real machine, its cache rebuilt from the plan
  // (materialise: the symbolic slots from the nearest checkpoint, each value read from the
  // data of its read's epoch); so do all lines after a coordinate that differs.
  static constexpr int kCheckpointLines = 16;
  enum class Mode : std::uint8_t { general, build, replay };
  // An exception's pixel is a weighted sum of the pixels it holds: the bilinear's integers
  // are exact (no rounding before the last shift), and the planar estimate and the degraded
  // copy are linear in the held corners, so the weights are fixed by xf, yf and which
  // corners are held.  out = clamp((Σ weight·pixel + 2^(2F-1)) >> 2F, 0, 255), per channel.
  struct PlanException {
    std::uint32_t x;
    std::uint32_t kind;
    std::int32_t weight[4];
    std::uint32_t off[4];  // pixel index (y·W + x) of each corner's read (weight 0: any pixel)
  };
  struct PlanLine {
    std::uint32_t exc_begin = 0, exc_end = 0;
    std::int32_t min_origin = 0;  // the oldest line whose read any pixel of this line uses
    std::int32_t suffix_min = 0;  // min_origin over this line and every later one
    InterpCounters delta;         // what the line adds to the counters
  };
  struct Plan {
    bool complete = false;
    PlanLine prime;
    std::vector<PlanLine> lines;
    std::vector<PlanException> exc;
    std::vector<SymSlot> checkpoints;  // the symbolic slots before lines 0, K, 2K, ... (w each)
    std::vector<SymSlot> sym;          // the symbolic machine's slots
    std::vector<PixelRecord> rec;      // one line's records
    InterpCounters sym_n;
  };
  struct Epoch {
    int start;  // first line read from it (-1: the priming pass)
    const std::uint8_t* base;
  };

  template <class Reader>
  const std::uint8_t* flat_base(Reader& read) const {
    return core::flat_base<C>(read, w_, h_);
  }
  const Coord* coord_row(int line) const { return plan_coords_.row(line); }
  // Whether a row is the plan's (PlanCoordinates::same_row); the plan is incomplete if not.
  bool same_row(int line, const Coord* coords) {
    if (plan_coords_.same_row(line, coords)) return true;
    if (plan_) plan_->complete = false;
    return false;
  }
  void drop_frame_plan() {
    frame_rows_ok_ = false;
    plan_coords_.forget_frame();
    if (plan_) plan_->complete = false;
  }

  template <class Reader>
  void plan_prime(const Coord* coords, int n, Reader& read) {
    const std::uint8_t* base = plan_on_ && n == w_ ? flat_base(read) : nullptr;
    line_no_ = 0;
    epochs_.clear();
    capture_line_ = kNoCapture;
    new_epoch_pending_ = false;
    general_until_ = 0;
    if (!base) {
      drop_frame_plan();
      mode_ = Mode::general;
      return cache_line<true>(slot_.data(), n_, coords, n, nullptr, read, nullptr);
    }
    plan_coords_.begin_frame();
    frame_rows_ok_ = true;
    const bool same = same_row(-1, coords);
    if (same && plan_ && plan_->complete) {
      mode_ = Mode::replay;
      epochs_.push_back({-1, base});
      n_ += plan_->prime.delta;
      ++ps_.frames_replayed;
      return;
    }
    mode_ = build_now(same) ? Mode::build : Mode::general;
    cache_line<true>(slot_.data(), n_, coords, n, nullptr, read, nullptr);
    if (mode_ == Mode::build) {
      if (!plan_) plan_ = std::make_unique<Plan>();
      Plan& p = *plan_;
      p.complete = false;
      p.lines.assign(std::size_t(h_), PlanLine{});
      p.exc.clear();
      p.sym.assign(std::size_t(w_), SymSlot{});
      p.rec.resize(std::size_t(w_));
      p.checkpoints.resize(std::size_t((h_ + kCheckpointLines - 1) / kCheckpointLines) * std::size_t(w_));
      p.sym_n = InterpCounters{};
      SymReader sr{-1};
      cache_line<true>(p.sym.data(), p.sym_n, coords, n, nullptr, sr, nullptr);
      p.prime.delta = p.sym_n;
    }
  }

  template <class Reader>
  void plan_scanline(const Coord* coords, int n, std::uint8_t* out, Reader& read, std::uint8_t* kinds) {
    const int line = line_no_ >= 0 ? line_no_++ : line_no_;
    const bool whole = plan_on_ && frame_rows_ok_ && n == w_ && line >= 0 && line < h_;
    const std::uint8_t* base = whole ? flat_base(read) : nullptr;
    if (!base) {  // no plan for the rest of this frame
      if (mode_ == Mode::replay) materialise(line);
      mode_ = Mode::general;
      drop_frame_plan();
      return cache_line<false>(slot_.data(), n_, coords, n, out, read, kinds);
    }
    if (mode_ == Mode::replay) {
      if (base != epochs_.back().base || new_epoch_pending_) {
        // New data from this line on: lines using values read before run the machine.
        new_epoch_pending_ = false;
        epochs_.push_back({line, base});
        ++ps_.epochs;
        const int until = stale_until(line);
        if (until > line) {
          if (line >= general_until_) materialise(line);
          general_until_ = std::max(general_until_, until);
        }
      }
      if (line < general_until_) {  // the machine's cache is current
        if (!same_row(line, coords)) mode_ = Mode::general;
        ++ps_.lines_general;
        return cache_line<false>(slot_.data(), n_, coords, n, out, read, kinds);
      }
      if (replay_line(line, coords, out, base, kinds)) return;
      // The plan no longer describes this frame: the machine from here on.
      same_row(line, coords);
      materialise(line);
      mode_ = Mode::general;
      return cache_line<false>(slot_.data(), n_, coords, n, out, read, kinds);
    }
    same_row(line, coords);  // (a plan records the rows it ran, whatever the last frame's were)
    cache_line<false>(slot_.data(), n_, coords, n, out, read, kinds);
    if (mode_ == Mode::build) build_line(line, coords);
    if (line == h_ - 1 && frame_rows_ok_) plan_coords_.end_frame();
  }

  // A mapping's plan is built on its first frame, so that a short run (a sweep's point) replays
  // from its second; but after a plan that was never replayed (coordinates that change every
  // frame) only on a frame whose coordinates are the last frame's: such a stream pays for the
  // symbolic machine once, not every frame.
  bool build_now(bool same) const {
    return same || ps_.frames_built == 0 || ps_.frames_replayed > replayed_at_build_;
  }

  // The first line from `from` on whose pixels use no read older than `from` (nor does any
  // line after it), or h.
  int stale_until(int from) const {
    const auto& lines = plan_->lines;
    int l = from;
    while (l < h_ && lines[std::size_t(l)].suffix_min < from) ++l;
    return l;
  }

  PlanException exception_of(int x, const PixelRecord& r, const Coord& q) const {
    const int one = 1 << f_, xf = q.x & (one - 1), yf = q.y & (one - 1);
    const std::int32_t beta[4] = {(one - xf) * (one - yf), xf * (one - yf), (one - xf) * yf, xf * yf};
    PlanException e{std::uint32_t(x), r.kind, {beta[0], beta[1], beta[2], beta[3]}, {0, 0, 0, 0}};
    const unsigned missing = ~unsigned(r.held) & kAll;
    if (missing && (missing & (missing - 1)) == 0) {
      // planar_estimate: a corner = its two edge-neighbours - the opposite one.
      const int m = __builtin_ctz(missing);
      const int opposite = 3 - m, n1 = m ^ 1, n2 = m ^ 2;
      e.weight[n1] += beta[m];
      e.weight[n2] += beta[m];
      e.weight[opposite] -= beta[m];
      e.weight[m] = 0;
    } else if (missing) {  // degraded: every missing corner is the pixel just read
      for (int c = 0; c < 4; ++c)
        if (missing & bit(c)) e.weight[r.target] += beta[c], e.weight[c] = 0;
    }
    for (int c = 0; c < 4; ++c) e.off[c] = r.corner[(r.held & bit(c)) ? c : r.target].off;
    return e;
  }

  // The symbolic machine on line `line`; its records into the plan.
  void build_line(int line, const Coord* coords) {
    Plan& p = *plan_;
    if (line % kCheckpointLines == 0)
      std::copy(p.sym.begin(), p.sym.end(), p.checkpoints.begin() + std::ptrdiff_t(line / kCheckpointLines) * w_);
    const InterpCounters before = p.sym_n;
    SymReader sr{line};
    cache_line<false>(p.sym.data(), p.sym_n, coords, w_, nullptr, sr, nullptr, p.rec.data());
    PlanLine& pl = p.lines[std::size_t(line)];
    pl.delta = p.sym_n;
    pl.delta -= before;
    pl.exc_begin = std::uint32_t(p.exc.size());
    std::int32_t oldest = line;
    for (int x = 0; x < w_; ++x) {
      const PixelRecord& r = p.rec[std::size_t(x)];
      const int xi = coords[x].x >> f_, yi = coords[x].y >> f_;
      const std::uint32_t x0 = std::uint32_t(std::clamp(xi, 0, w_ - 1)), x1 = std::uint32_t(std::clamp(xi + 1, 0, w_ - 1));
      const std::uint32_t y0 = std::uint32_t(std::clamp(yi, 0, h_ - 1)), y1 = std::uint32_t(std::clamp(yi + 1, 0, h_ - 1));
      const std::uint32_t w = std::uint32_t(w_);
      const std::uint32_t canon[4] = {y0 * w + x0, y0 * w + x1, y1 * w + x0, y1 * w + x1};
      bool plain = r.kind == std::uint8_t(PixelKind::exact) && r.held == kAll;
      for (int c = 0; c < 4; ++c) {
        if (!(r.held & bit(c))) continue;
        oldest = std::min(oldest, r.corner[c].line);
        plain = plain && r.corner[c].off == canon[c];
      }
      if (!plain) p.exc.push_back(exception_of(x, r, coords[x]));
    }
    pl.exc_end = std::uint32_t(p.exc.size());
    pl.min_origin = oldest;
    if (line == h_ - 1) {
      std::int32_t m = h_;
      for (int l = h_ - 1; l >= 0; --l) {
        m = std::min(m, p.lines[std::size_t(l)].min_origin);
        p.lines[std::size_t(l)].suffix_min = m;
      }
      p.complete = true;
      ++ps_.frames_built;
      replayed_at_build_ = ps_.frames_replayed;
    }
  }

  // A line made from the plan, every value from `base` (the current data: no pixel of the
  // line uses an older read).  False if the line's coordinates are not the plan's (`out` is
  // then to be made again).
  bool replay_line(int line, const Coord* coords, std::uint8_t* out, const std::uint8_t* base, std::uint8_t* kinds) {
    const Plan& p = *plan_;
    const PlanLine& pl = p.lines[std::size_t(line)];
    if (!plan_coords_.four_point_if_same(line, coords, base, C, f_, out)) return false;
    if (kinds) std::memset(kinds, std::uint8_t(PixelKind::exact), std::size_t(w_));
    const int half = 1 << (2 * f_ - 1), shift = 2 * f_;
    for (std::uint32_t i = pl.exc_begin; i < pl.exc_end; ++i) {
      const PlanException& e = p.exc[i];
      const std::uint8_t* px[4];
      for (int c = 0; c < 4; ++c) px[c] = base + std::size_t(e.off[c]) * C;
      std::uint8_t* o = out + std::size_t(e.x) * C;
      for (int ch = 0; ch < C; ++ch) {
        const int v = e.weight[0] * px[0][ch] + e.weight[1] * px[1][ch] + e.weight[2] * px[2][ch] +
                      e.weight[3] * px[3][ch];
        o[ch] = std::uint8_t(std::clamp((v + half) >> shift, 0, 255));
      }
      if (kinds) kinds[e.x] = std::uint8_t(e.kind);
    }
    n_ += pl.delta;
    ++ps_.lines_replayed;
    return true;
  }

  // The symbolic cache as it stands before line `line` of this frame, into plan_->sym: from
  // the capture if there is one (a value captured, not read), else from the checkpoint before
  // the line, run on to the line.
  void symbolic_slots(int line) {
    Plan& p = *plan_;
    line = std::clamp(line, 0, h_);
    int from;
    if (capture_line_ != kNoCapture && capture_line_ <= line) {
      for (int x = 0; x < w_; ++x)
        p.sym[std::size_t(x)] = {PixelSource{std::uint32_t(x), kCapturedLine}, captured_rowv_[std::size_t(x)]};
      from = capture_line_;
    } else {
      const int cp = std::min(line / kCheckpointLines, (h_ - 1) / kCheckpointLines);
      std::copy(p.checkpoints.begin() + std::ptrdiff_t(cp) * w_, p.checkpoints.begin() + std::ptrdiff_t(cp + 1) * w_,
                p.sym.begin());
      from = cp * kCheckpointLines;
    }
    InterpCounters scratch;
    for (int l = from; l < line; ++l) {
      SymReader sr{l};
      cache_line<false>(p.sym.data(), scratch, coord_row(l), w_, nullptr, sr, nullptr);
    }
  }
  // A symbolic value's pixel: captured, or read from the data of its read's epoch.
  Word value_of(const PixelSource& src) const {
    if (src.line == kCapturedLine) return captured_[src.off];
    const Epoch* e = &epochs_.front();
    for (const Epoch& x : epochs_)
      if (x.start <= src.line) e = &x;
    return load_pixel(e->base + std::size_t(src.off) * C);
  }
  // The real machine's cache as it stands before line `line` of this frame.
  void materialise(int line) {
    symbolic_slots(line);
    for (int x = 0; x < w_; ++x) {
      const SymSlot& s = plan_->sym[std::size_t(x)];
      Slot& r = slot_[std::size_t(x)];
      r.rowv = s.rowv;
      r.pix = s.valid() ? value_of(s.pix) : 0;
    }
    ++ps_.materialised;
  }
  // The cache before line `line` valued while the data it came from is intact.
  void capture(int line) {
    symbolic_slots(line);
    std::vector<Word> values(static_cast<std::size_t>(w_));
    captured_rowv_.resize(std::size_t(w_));
    for (int x = 0; x < w_; ++x) {
      const SymSlot& s = plan_->sym[std::size_t(x)];
      values[std::size_t(x)] = s.valid() ? value_of(s.pix) : 0;
      captured_rowv_[std::size_t(x)] = s.rowv;
    }
    captured_.swap(values);
    capture_line_ = std::clamp(line, 0, h_);
    ++ps_.captures;
  }

  // four: pixel 0 waits for its own 4 reads, then 4 reads a pixel (or its slot, if longer);
  // cache1: pixel 0 waits for the 4 line-start loads, then one read a pixel, in its slot.
  LineTiming affine_timing(std::uint64_t pace, std::uint64_t pixels) const {
    const std::uint64_t lead = variant_ == InterpVariant::four ? 3 : 4;
    const std::uint64_t step = variant_ == InterpVariant::four ? std::max<std::uint64_t>(4, pace) : pace;
    return {lead, pixels ? lead + step * (pixels - 1) + 1 : lead, 0, step, nullptr};
  }

  // cache2's counters in the common form: fetches in the lead are the blanking reads.
  void sync_lookahead() {
    const auto& st = la_->stats();
    n_.output_pixels = st.pixels;
    n_.framestore_reads = st.fetches - st.lead_fetches;
    n_.blanking_reads = st.lead_fetches;
    n_.priming_reads = st.priming_fetches;
    n_.cache_reads = st.cache_reads;
    n_.cache_writes = st.cache_writes;
    n_.cache_alias_errors = st.alias_errors;
    n_.lookahead_stalls = st.stalls;
    for (std::size_t i = 0; i < n_.scenario.size(); ++i) n_.scenario[i] = st.scenario[i];
  }

  std::unique_ptr<LookaheadInterpolator<C>> la_;  // cache2
  LineTiming line_;
  std::uint64_t pace_ = 1;
  InterpVariant variant_;
  int w_, h_, f_;
  bool steady_loop_ = true;
  std::vector<Slot> slot_;
  InterpCounters n_;

  // The frame plan (cache1).
  bool plan_on_ = true;
  std::unique_ptr<Plan> plan_;
  std::uint64_t replayed_at_build_ = 0;  // ps_.frames_replayed when the last plan was complete
  PlanCoordinates plan_coords_;  // the rows the plan was made for
  Mode mode_ = Mode::general;
  int line_no_ = -1;           // the next line of this frame
  bool frame_rows_ok_ = false;  // every row of this frame so far was a whole row of a flat reader
  int general_until_ = 0;       // replayed frame: lines before this run the machine
  std::vector<Epoch> epochs_;   // replayed frame: the data its reads came from, in order
  static constexpr int kNoCapture = -1000, kCapturedLine = -2;
  int capture_line_ = kNoCapture;  // replayed frame: the cache before this line is in captured_
  std::vector<Word> captured_;
  std::vector<std::int32_t> captured_rowv_;
  bool new_epoch_pending_ = false;
  PlanStats ps_;
};

}  // namespace lensvp::core
