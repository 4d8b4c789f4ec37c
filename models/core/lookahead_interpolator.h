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
#include <memory>
#include <type_traits>
#include <vector>

#include "bilinear.h"
#include "four_point_row.h"
#include "mapping.h"
#include "plan_coordinates.h"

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
        go_(std::size_t(width)), plan_coords_(width, height) {}

  // Clocks per pixel slot: 1 runs as fast as the fetches allow; N > 1 paces the interpolator
  // to one pixel per N clocks (the fetch unit keeps one read a clock).
  void set_pacing(int clocks_per_pixel) { pace_ = std::uint64_t(std::max(clocks_per_pixel, 1)); }
  // A line's timing only (a line the hardware will not make, for the demand it would have
  // been): the line is run and scheduled, its counters are not kept.
  template <class Reader>
  LineTiming timing_of(const Coord* coords, int n, Reader& read) {
    leave_plan(line_no_);  // (a dropped line: the rest of the frame runs the machine)
    frame_rows_ok_ = false;
    const Stats st = st_;
    const std::uint64_t fetched = fetched_;
    discard_.resize(std::size_t(std::max(n, 0)) * C);
    run<false>(slots_.data(), coords, n, discard_.data(), read);
    schedule(n);
    st_ = st;
    fetched_ = fetched;
    return line_;
  }

  // The last line's timing at another pacing (its fetch list replayed; nothing else changes).
  LineTiming timing_at(int clocks_per_pixel, int n) {
    if (need_line_ >= 0) rebuild_need(need_line_);
    scratch_.resize(go_.size());
    std::uint64_t lead_issued = 0;
    return replay(std::uint64_t(std::max(clocks_per_pixel, 1)), n, scratch_.data(), &lead_issued);
  }

  void begin_frame() {
    for (auto& sl : slots_) sl.valid = 0;
    mode_ = Mode::general;
    line_no_ = -1;
    frame_rows_ok_ = false;
  }

  template <class Reader>
  void prime(const Coord* coords, int n, Reader& read) {
    if (plan_prime(coords, n, read)) return;
    prime_machine(coords, n, read);
  }

  template <class Reader>
  void scanline(const Coord* coords, int n, std::uint8_t* out, Reader& read) {
    if (plan_scanline(coords, n, out, read)) return;
    line_start_st_ = st_;
    run<false>(slots_.data(), coords, n, out, read);
    schedule(n);
    if (mode_ == Mode::build) build_line(line_no_ - 1, coords);
  }

  // The frame plan, as cache1's (interpolator.h, README.md "The frame plan"): a frame whose
  // coordinates are the last frame's is made from the plan built on that frame: the four-point
  // row from the current data, the aliased pixels patched, the counters and the line's schedule
  // (its fetch counts, stalls, when each pixel went) taken from the plan.  Here anything out of
  // the plain (a reader whose data is not the frame's, other coordinates, a dropped line, the
  // data about to change) brings the machine's cache up to date by running the machine over the
  // frame's lines so far on the same data (its counters not counted again), and the rest of the
  // frame runs the machine.
  void set_plan(bool on) { plan_on_ = on; }
  // As Interpolator::set_coordinate_frame: the rows known by place and id, not compared.
  void set_coordinate_frame(const Coord* frame, std::uint64_t id) {
    plan_coords_.set_frame(frame, id);
  }
  std::uint64_t lines_replayed() const { return lines_replayed_; }
  void release_plan() {
    plan_.reset();
    plan_coords_.release();
    begin_frame();
  }
  void source_will_change(const std::uint8_t* base) {
    if (mode_ == Mode::replay && base == frame_base_) leave_plan(line_no_);
  }

  const Stats& stats() const { return st_; }
  const LineTiming& last_line() const { return line_; }

 private:
  template <class V>
  struct SlotT {
    V pix{};                  // C bytes packed (symbolic: the read it came from)
    std::uint8_t valid = 0;
    std::uint8_t tag = 0;     // row & 3
    std::int32_t row = 0;     // checker: the true row
  };
  using Slot = SlotT<std::uint32_t>;
  // The plan's symbolic machine holds where each value was read (pixel index) instead of it.
  struct Src {
    std::uint32_t off = 0;
  };
  struct SymReader {};
  template <class V, class Reader>
  V fetch(Reader& read, int x, int y) const {
    if constexpr (std::is_same_v<V, Src>) return Src{std::uint32_t(y) * std::uint32_t(w_) + std::uint32_t(x)};
    else return load(read(x, y));
  }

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

  template <bool kPriming, class V, class Reader>
  void run(SlotT<V>* const slots, const Coord* coords, int n, std::uint8_t* out, Reader& read, Src* rec = nullptr) {
    constexpr bool kSym = std::is_same_v<V, Src>;
    const int wmax = w_ - 1, hmax = h_ - 1, fmask = (1 << f_) - 1;
    V nb[4] = {};  // held neighbourhood A, B, C, D (C bytes packed)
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
      SlotT<V>* pair = &slots[std::size_t(col) * 2];
      for (int r = 0; r < 2; ++r) {
        const int corner = r ? kD : kB, row = yi + r;
        if (held >> corner & 1u) continue;
        const SlotT<V>& sl = pair[row & 1];
        if (!sl.valid || ((sl.tag - row) & 3) != 0) continue;  // 2-bit tag: this row or not
        alias += sl.row != row;
        nb[corner] = sl.pix;
        held |= 1u << corner;
      }
      // The fetch unit's work for this pixel: every corner still missing.
      if (held != 0xF)
        for (int c = 0; c < 4; ++c)
          if (!(held >> c & 1u)) {
            nb[c] = fetch<V>(read, std::clamp(xi + (c & 1), 0, wmax), std::clamp(yi + (c >> 1), 0, hmax));
            ++fetched;
          }
      held = 0xF;
      if constexpr (kSym) {
        if (rec && !kPriming)
          for (int c = 0; c < 4; ++c) rec[std::size_t(i) * 4 + std::size_t(c)] = nb[c];
      } else if (!kPriming) {
        need_[std::size_t(i)] = fetched;
        bilinear_genuine_px<C>(nb[kA], nb[kB], nb[kC], nb[kD], coords[i].x & fmask, coords[i].y & fmask, f_,
                               out + std::size_t(i) * C);
        ++st_.scenario[std::size_t(scen)];
      }
      // Write back the right column, each pixel in the slot of its row's parity.
      SlotT<V>& top = pair[yi & 1];
      SlotT<V>& bottom = pair[(yi + 1) & 1];
      top = {nb[kB], 1, std::uint8_t(yi & 3), yi};
      bottom = {nb[kD], 1, std::uint8_t((yi + 1) & 3), yi + 1};
    }
    if constexpr (kSym) return;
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

  template <class Reader>
  void prime_machine(const Coord* coords, int n, Reader& read) {
    const std::uint64_t before = fetched_;
    run<true>(slots_.data(), coords, n, nullptr, read);
    st_.priming_fetches += fetched_ - before;
  }

  // ---- The frame plan --------------------------------------------------------------------
  enum class Mode : std::uint8_t { general, build, replay };
  struct PlanException {  // an aliased pixel: the four corners it holds, the bilinear's weights
    std::uint32_t x;
    std::int32_t weight[4];
    std::uint32_t off[4];
  };
  struct PlanLine {
    std::uint32_t exc_begin = 0, exc_end = 0;
    Stats delta;  // what the line adds (its schedule's stalls and lead fetches included)
    std::uint64_t fetched = 0;
    std::uint64_t cycles = 0;
    std::int64_t go_at = -1;  // its go clocks in Plan::go, or -1: lead + pace·p (no stall)
  };
  struct Plan {
    bool complete = false;
    std::uint64_t pace = 1;
    Stats prime_delta;
    std::uint64_t prime_fetched = 0;
    std::vector<PlanLine> lines;
    std::vector<PlanException> exc;
    std::vector<std::uint8_t> fetches;  // per pixel: the fetches it issued
    std::vector<std::uint32_t> go;
    std::vector<SlotT<Src>> sym;
    std::vector<Src> rec;
  };
  struct FlatReader {
    const std::uint8_t* base;
    std::size_t row;
    const std::uint8_t* operator()(int x, int y) const { return base + std::size_t(y) * row + std::size_t(x) * C; }
  };

  template <class Reader>
  const std::uint8_t* flat_base(Reader& read) const {
    return core::flat_base<C>(read, w_, h_);
  }
  const Coord* coord_row(int line) const { return plan_coords_.row(line); }
  bool same_row(int line, const Coord* coords) {
    if (plan_coords_.same_row(line, coords)) return true;
    if (plan_) plan_->complete = false;
    return false;
  }
  static void add(Stats& a, const Stats& b, int sign) {
    const std::uint64_t s = std::uint64_t(std::int64_t(sign));
    a.fetches += s * b.fetches, a.lead_fetches += s * b.lead_fetches, a.priming_fetches += s * b.priming_fetches;
    a.cache_reads += s * b.cache_reads, a.cache_writes += s * b.cache_writes, a.alias_errors += s * b.alias_errors;
    a.stalls += s * b.stalls, a.pixels += s * b.pixels;
    for (std::size_t i = 0; i < a.scenario.size(); ++i) a.scenario[i] += s * b.scenario[i];
  }

  // True when the priming pass is made (from the plan, or by the machine here).
  template <class Reader>
  bool plan_prime(const Coord* coords, int n, Reader& read) {
    line_no_ = 0;
    const std::uint8_t* base = plan_on_ && n == w_ ? flat_base(read) : nullptr;
    frame_base_ = base;
    if (!base) {
      frame_rows_ok_ = false;
      plan_coords_.forget_frame();
      if (plan_) plan_->complete = false;
      mode_ = Mode::general;
      return false;
    }
    plan_coords_.begin_frame();
    frame_rows_ok_ = true;
    const bool same = same_row(-1, coords);
    if (same && plan_ && plan_->complete) {
      mode_ = Mode::replay;
      add(st_, plan_->prime_delta, 1);
      fetched_ += plan_->prime_fetched;
      ++replayed_;
      return true;
    }
    // As cache1's (Interpolator::build_now): a mapping's first frame builds, unless the last
    // plan was never replayed.
    mode_ = same || !built_ || replayed_ > replayed_at_build_ ? Mode::build : Mode::general;
    const Stats st = st_;
    const std::uint64_t fetched = fetched_;
    prime_machine(coords, n, read);
    if (mode_ == Mode::build) {
      if (!plan_) plan_ = std::make_unique<Plan>();
      Plan& p = *plan_;
      p.complete = false;
      p.pace = pace_;
      p.prime_delta = st_;
      add(p.prime_delta, st, -1);
      p.prime_fetched = fetched_ - fetched;
      p.lines.assign(std::size_t(h_), PlanLine{});
      p.exc.clear();
      p.go.clear();
      p.fetches.resize(std::size_t(w_) * std::size_t(h_));
      p.sym.assign(slots_.size(), SlotT<Src>{});
      p.rec.resize(std::size_t(w_) * 4);
      SymReader sr;
      run<true>(p.sym.data(), coords, n, nullptr, sr);
    }
    return true;
  }

  // True when the plan made the line.
  template <class Reader>
  bool plan_scanline(const Coord* coords, int n, std::uint8_t* out, Reader& read) {
    const int line = line_no_ >= 0 ? line_no_++ : line_no_;
    const bool whole = plan_on_ && frame_rows_ok_ && n == w_ && line >= 0 && line < h_;
    const std::uint8_t* base = whole ? flat_base(read) : nullptr;
    if (!base) {  // no plan for the rest of this frame, nor from it
      leave_plan(line);
      frame_rows_ok_ = false;
      plan_coords_.forget_frame();
      if (plan_) plan_->complete = false;
      return false;
    }
    // Other data (a bank swap): the plan still holds, but this frame's replay ends here.
    if (base != frame_base_ && mode_ == Mode::replay) leave_plan(line);
    if (mode_ == Mode::replay) {
      if (replay_line(line, coords, out, base)) return true;
      same_row(line, coords);
      leave_plan(line);
      return false;
    }
    same_row(line, coords);  // (a plan records the rows it ran, whatever the last frame's were)
    if (line == h_ - 1 && frame_rows_ok_) plan_coords_.end_frame();
    return false;  // (build: the caller runs the machine, then build_line)
  }

  void build_line(int line, const Coord* coords) {
    if (mode_ != Mode::build || line < 0) return;
    Plan& p = *plan_;
    PlanLine& pl = p.lines[std::size_t(line)];
    SymReader sr;
    run<false>(p.sym.data(), coords, w_, nullptr, sr, p.rec.data());
    pl.delta = st_;
    add(pl.delta, line_start_st_, -1);
    pl.fetched = need_[std::size_t(w_ - 1)];
    std::uint8_t* fc = p.fetches.data() + std::size_t(line) * std::size_t(w_);
    for (int x = 0; x < w_; ++x) fc[x] = std::uint8_t(need_[std::size_t(x)] - (x ? need_[std::size_t(x - 1)] : 0));
    pl.cycles = line_.cycles;
    bool affine = true;
    for (int x = 0; x < w_; ++x) affine = affine && go_[std::size_t(x)] == line_.lead + pace_ * std::uint64_t(x);
    pl.go_at = affine ? -1 : std::int64_t(p.go.size());
    if (!affine) p.go.insert(p.go.end(), go_.begin(), go_.begin() + w_);
    pl.exc_begin = std::uint32_t(p.exc.size());
    const int one = 1 << f_;
    for (int x = 0; x < w_; ++x) {
      const int xi = coords[x].x >> f_, yi = coords[x].y >> f_;
      const std::uint32_t x0 = std::uint32_t(std::clamp(xi, 0, w_ - 1)), x1 = std::uint32_t(std::clamp(xi + 1, 0, w_ - 1));
      const std::uint32_t y0 = std::uint32_t(std::clamp(yi, 0, h_ - 1)), y1 = std::uint32_t(std::clamp(yi + 1, 0, h_ - 1));
      const std::uint32_t w = std::uint32_t(w_);
      const std::uint32_t canon[4] = {y0 * w + x0, y0 * w + x1, y1 * w + x0, y1 * w + x1};
      const Src* r = &p.rec[std::size_t(x) * 4];
      if (r[0].off == canon[0] && r[1].off == canon[1] && r[2].off == canon[2] && r[3].off == canon[3]) continue;
      const int xf = coords[x].x & (one - 1), yf = coords[x].y & (one - 1);
      p.exc.push_back({std::uint32_t(x),
                       {(one - xf) * (one - yf), xf * (one - yf), (one - xf) * yf, xf * yf},
                       {r[0].off, r[1].off, r[2].off, r[3].off}});
    }
    pl.exc_end = std::uint32_t(p.exc.size());
    if (line == h_ - 1) {
      p.complete = built_ = true;
      replayed_at_build_ = replayed_;
    }
  }

  bool replay_line(int line, const Coord* coords, std::uint8_t* out, const std::uint8_t* base) {
    const Plan& p = *plan_;
    if (p.pace != pace_) return false;
    const PlanLine& pl = p.lines[std::size_t(line)];
    if (!plan_coords_.four_point_if_same(line, coords, base, C, f_, out)) return false;
    const int half = 1 << (2 * f_ - 1), shift = 2 * f_;
    for (std::uint32_t i = pl.exc_begin; i < pl.exc_end; ++i) {
      const PlanException& e = p.exc[i];
      std::uint8_t* o = out + std::size_t(e.x) * C;
      for (int ch = 0; ch < C; ++ch) {
        int v = 0;
        for (int c = 0; c < 4; ++c) v += e.weight[c] * base[std::size_t(e.off[c]) * C + std::size_t(ch)];
        o[ch] = std::uint8_t(std::clamp((v + half) >> shift, 0, 255));
      }
    }
    add(st_, pl.delta, 1);
    fetched_ += pl.fetched;
    const std::uint64_t lead = std::uint64_t(s_.lead_clocks);
    if (pl.go_at < 0)
      for (int x = 0; x < w_; ++x) go_[std::size_t(x)] = std::uint32_t(lead + pace_ * std::uint64_t(x));
    else
      std::copy(p.go.begin() + pl.go_at, p.go.begin() + pl.go_at + w_, go_.begin());
    line_ = {lead, pl.cycles, pl.delta.stalls, pace_, go_.data()};
    need_line_ = line;  // need_ made from the plan's counts only if asked for (timing_at)
    ++lines_replayed_;
    return true;
  }
  void rebuild_need(int line) {
    const std::uint8_t* fc = plan_->fetches.data() + std::size_t(line) * std::size_t(w_);
    std::uint64_t total = 0;
    for (int x = 0; x < w_; ++x) need_[std::size_t(x)] = total += fc[x];
    need_line_ = -1;
  }

  // The machine's cache brought up to date: the frame's lines so far run again on the frame's
  // data (its counters, timing and need kept as they were), then the machine runs on.
  void leave_plan(int lines_done) {
    if (mode_ != Mode::replay) {
      if (mode_ == Mode::build) mode_ = Mode::general;
      return;
    }
    mode_ = Mode::general;
    if (need_line_ >= 0) rebuild_need(need_line_);
    const Stats st = st_;
    const std::uint64_t fetched = fetched_;
    const std::vector<std::uint64_t> need = need_;
    const LineTiming line = line_;
    FlatReader rd{frame_base_, std::size_t(w_) * C};
    discard_.resize(std::size_t(w_) * C);
    for (auto& sl : slots_) sl.valid = 0;
    run<true>(slots_.data(), coord_row(-1), w_, nullptr, rd);
    for (int l = 0; l < lines_done && l < h_; ++l) run<false>(slots_.data(), coord_row(l), w_, discard_.data(), rd);
    st_ = st;
    fetched_ = fetched;
    need_ = need;
    line_ = line;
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
  Stats line_start_st_;  // st_ before the line being built

  bool plan_on_ = true;
  std::unique_ptr<Plan> plan_;
  PlanCoordinates plan_coords_;  // the rows the plan was made for
  Mode mode_ = Mode::general;
  int line_no_ = -1;
  bool frame_rows_ok_ = false;
  const std::uint8_t* frame_base_ = nullptr;  // the data this frame reads
  int need_line_ = -1;                        // need_ is that plan line's (not yet made)
  std::uint64_t lines_replayed_ = 0;
  std::uint64_t replayed_ = 0, replayed_at_build_ = 0;  // frames started from a plan: all, and when the last was built
  bool built_ = false;                                   // a plan has been completed
};

}  // namespace lensvp::core
