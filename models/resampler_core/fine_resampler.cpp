#include "resampler_core/fine_resampler.h"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <string>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace lensvp::resampler {

namespace {

inline std::uint16_t round_clamp(std::int32_t acc, int frac_bits) {
  const std::int32_t v = (acc + (1 << (frac_bits - 1))) >> frac_bits;
  return static_cast<std::uint16_t>(v < 0 ? 0 : (v > 65535 ? 65535 : v));
}

// One vertical run: n contiguous samples, taps rows, one phase.  T = 0: taps at run time.
template <int T>
void vertical_run(const std::uint16_t* const* rows, const std::int32_t* h, int taps, int frac_bits, int n,
                  std::uint16_t* out) {
  const int nt = T > 0 ? T : taps;
  for (int c = 0; c < n; ++c) {
    std::int32_t acc = 0;
    for (int k = 0; k < nt; ++k) acc += h[k] * std::int32_t(rows[k][c]);
    out[c] = round_clamp(acc, frac_bits);
  }
}

// Output pixels [x0, x1) of a horizontal row of C interleaved channels.  T = 0: taps at run
// time; C = 0: channels at run time.
template <int T, int C>
void horizontal_pixels(const std::int32_t* start, const std::uint8_t* phase, const FirBank& bank, int width,
                       int channels, const std::uint16_t* vert, std::uint16_t* out, int x0, int x1) {
  const int nt = T > 0 ? T : bank.taps, nc = C > 0 ? C : channels;
  const int last = width - 1;
  for (int x = x0; x < x1; ++x) {
    const std::int32_t* h = bank.phase(phase[x]);
    const int s = start[x];
    if (s >= 0 && s + nt - 1 <= last) {
      const std::uint16_t* v = vert + std::ptrdiff_t(s) * nc;
      for (int ch = 0; ch < nc; ++ch) {
        std::int32_t acc = 0;
        for (int k = 0; k < nt; ++k) acc += h[k] * std::int32_t(v[k * nc + ch]);
        out[x * nc + ch] = round_clamp(acc, bank.frac_bits);
      }
    } else {  // the border column is replicated
      for (int ch = 0; ch < nc; ++ch) {
        std::int32_t acc = 0;
        for (int k = 0; k < nt; ++k) {
          const int col = std::clamp(s + k, 0, last);
          acc += h[k] * std::int32_t(vert[std::ptrdiff_t(col) * nc + ch]);
        }
        out[x * nc + ch] = round_clamp(acc, bank.frac_bits);
      }
    }
  }
}

#if defined(__SSE2__)
// The same sums with 16-bit multiplies (SSE2 pmaddwd): a sample s enters as the int16 s - 32768
// (its top bit flipped), so sum(c·s) = sum(c·(s - 32768)) + 32768·sum(c); `bias` carries that
// term and the rounding.  The clamp to [0, 65535] is a signed 16-bit saturation of v - 32768.
// Integer arithmetic throughout: the bits equal the scalar loops'.
inline __m128i round_clamp_x4(__m128i acc, __m128i shift) {
  return _mm_sub_epi32(_mm_sra_epi32(acc, shift), _mm_set1_epi32(32768));
}

// rows: 8 pointers (taps beyond the bank's have coefficient 0).
void vertical_run_sse2(const std::uint16_t* const* rows, const std::int16_t* c8, std::int32_t bias, int frac_bits,
                       int n, std::uint16_t* out) {
  const __m128i flip = _mm_set1_epi16(std::int16_t(0x8000)), shift = _mm_cvtsi32_si128(frac_bits);
  __m128i pair[4];
  for (int j = 0; j < 4; ++j)
    pair[j] = _mm_set1_epi32(std::int32_t((std::uint32_t(std::uint16_t(c8[2 * j + 1])) << 16) |
                                          std::uint16_t(c8[2 * j])));
  const __m128i vb = _mm_set1_epi32(bias);
  for (int c = 0; c < n; c += 8) {
    __m128i lo = vb, hi = vb;
    for (int j = 0; j < 4; ++j) {
      const __m128i a = _mm_xor_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(rows[2 * j] + c)), flip);
      const __m128i b = _mm_xor_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(rows[2 * j + 1] + c)), flip);
      lo = _mm_add_epi32(lo, _mm_madd_epi16(_mm_unpacklo_epi16(a, b), pair[j]));
      hi = _mm_add_epi32(hi, _mm_madd_epi16(_mm_unpackhi_epi16(a, b), pair[j]));
    }
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + c),
                     _mm_xor_si128(_mm_packs_epi32(round_clamp_x4(lo, shift), round_clamp_x4(hi, shift)), flip));
  }
}

// Transpose-add: lane i = the sum of the four lanes of r[i].
inline __m128i sum_lanes_x4(const __m128i* r) {
  const __m128i s01 = _mm_add_epi32(_mm_unpacklo_epi32(r[0], r[1]), _mm_unpackhi_epi32(r[0], r[1]));
  const __m128i s23 = _mm_add_epi32(_mm_unpacklo_epi32(r[2], r[3]), _mm_unpackhi_epi32(r[2], r[3]));
  return _mm_add_epi32(_mm_unpacklo_epi64(s01, s23), _mm_unpackhi_epi64(s01, s23));
}

// One RGB-interleaved output pixel whose 8-pixel window (24 samples) lies inside the row:
// coef24 holds, per channel, the taps at every third sample.  Writes 4 samples (the 4th is the
// next pixel's first, written again by it) unless `last`.
inline void horizontal_rgb_sse2(const std::uint16_t* window, const std::int16_t* coef24, std::int32_t bias,
                                __m128i shift, bool last, std::uint16_t* out) {
  const __m128i flip = _mm_set1_epi16(std::int16_t(0x8000));
  __m128i a[3], r[4];
  for (int i = 0; i < 3; ++i)
    a[i] = _mm_xor_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(window + 8 * i)), flip);
  for (int ch = 0; ch < 3; ++ch) {
    const std::int16_t* c = coef24 + 24 * ch;
    r[ch] = _mm_add_epi32(
        _mm_add_epi32(_mm_madd_epi16(a[0], _mm_loadu_si128(reinterpret_cast<const __m128i*>(c))),
                      _mm_madd_epi16(a[1], _mm_loadu_si128(reinterpret_cast<const __m128i*>(c + 8)))),
        _mm_madd_epi16(a[2], _mm_loadu_si128(reinterpret_cast<const __m128i*>(c + 16))));
  }
  r[3] = _mm_setzero_si128();
  const __m128i v = round_clamp_x4(_mm_add_epi32(sum_lanes_x4(r), _mm_set1_epi32(bias)), shift);
  const __m128i packed = _mm_xor_si128(_mm_packs_epi32(v, v), flip);
  if (!last) {
    _mm_storel_epi64(reinterpret_cast<__m128i*>(out), packed);
  } else {
    alignas(16) std::uint16_t tmp[8];
    _mm_store_si128(reinterpret_cast<__m128i*>(tmp), packed);
    std::copy_n(tmp, 3, out);
  }
}

// Four output pixels whose 8-sample windows lie inside the row.
inline void horizontal_x4_sse2(const std::uint16_t* vert, const std::int32_t* start, const std::uint8_t* phase,
                               const std::int16_t* coef8, const std::int32_t* bias, __m128i shift,
                               std::uint16_t* out) {
  const __m128i flip = _mm_set1_epi16(std::int16_t(0x8000));
  __m128i r[4];
  for (int i = 0; i < 4; ++i)
    r[i] = _mm_madd_epi16(_mm_xor_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(vert + start[i])), flip),
                          _mm_loadu_si128(reinterpret_cast<const __m128i*>(coef8 + 8 * phase[i])));
  __m128i acc = sum_lanes_x4(r);
  acc = _mm_add_epi32(acc, _mm_setr_epi32(bias[phase[0]], bias[phase[1]], bias[phase[2]], bias[phase[3]]));
  const __m128i v = round_clamp_x4(acc, shift);
  _mm_storel_epi64(reinterpret_cast<__m128i*>(out), _mm_xor_si128(_mm_packs_epi32(v, v), flip));
}
#endif

}  // namespace

FineResampler::FineResampler(DisplacementMesh mesh, FirBank bank, ResamplerConfig cfg)
    : mesh_(std::move(mesh)), bank_(std::move(bank)), cfg_(cfg) {
  check_bank(bank_);
  const int w = mesh_.width, h = mesh_.height, T = bank_.taps;
  if (w < 1 || h < 1 || mesh_.coeff_x.size() != std::size_t(mesh_.cols) * mesh_.rows ||
      mesh_.coeff_y.size() != mesh_.coeff_x.size())
    throw std::invalid_argument("FineResampler: mesh is empty or its coefficients do not match its size");
  if (cfg_.line_buffer_lines < T)
    throw std::invalid_argument("line buffer of " + std::to_string(cfg_.line_buffer_lines) +
                                " lines is shorter than the " + std::to_string(T) + "-tap vertical filter");
  const int base_lo = bank_.first_tap(0), base_hi = base_lo + T - 1;  // the window with no displacement
  std::vector<std::int32_t> d(static_cast<std::size_t>(w), 0);
  vruns_.resize(static_cast<std::size_t>(h));
  rows_.resize(static_cast<std::size_t>(h));
  int reach = 0, worst_row = 0;
  for (int y = 0; y < h; ++y) {
    displacement_row(mesh_, Axis::y, y, d.data());
    auto& runs = vruns_[std::size_t(y)];
    int lo = INT32_MAX, hi = INT32_MIN;
    for (int c = 0; c < w; ++c) {
      int ip = 0, p = 0;
      split_position(d[c], bank_.phases, ip, p);
      const int first = ip + bank_.first_tap(p);  // relative to y
      lo = std::min(lo, first);
      hi = std::max(hi, first + T - 1);
      const int r = std::max(base_lo - first, first + T - 1 - base_hi);
      if (r > reach) {
        reach = r;
        worst_row = y;
      }
      if (!runs.empty() && runs.back().first_row == y + first && runs.back().phase == p)
        runs.back().end = c + 1;
      else
        runs.push_back({c, c + 1, y + first, p});
    }
    rows_[std::size_t(y)] = {std::clamp(y + lo, 0, h - 1), std::clamp(y + hi, 0, h - 1)};
  }
  reach_ = reach;
  lines_needed_ = 2 * reach + T;
  if (lines_needed_ > cfg_.line_buffer_lines)
    throw std::invalid_argument("mesh needs a line buffer of " + std::to_string(lines_needed_) + " lines (2 x " +
                                std::to_string(reach) + " px vertical displacement, at output row " +
                                std::to_string(worst_row) + ", + " + std::to_string(T) + " taps); the buffer holds " +
                                std::to_string(cfg_.line_buffer_lines));
  hstart_.resize(std::size_t(w) * h);
  hphase_.resize(hstart_.size());
  for (int y = 0; y < h; ++y) {
    displacement_row(mesh_, Axis::x, y, d.data());
    for (int x = 0; x < w; ++x) {
      int ip = 0, p = 0;
      split_position(d[x], bank_.phases, ip, p);
      const std::size_t i = std::size_t(y) * w + x;
      hstart_[i] = x + ip + bank_.first_tap(p);
      hphase_[i] = static_cast<std::uint8_t>(p);
      if (x > 0) {
        const int step = hstart_[i] - hstart_[i - 1];
        min_hstep_ = (x == 1 && y == 0) ? step : std::min(min_hstep_, step);
        max_hstep_ = (x == 1 && y == 0) ? step : std::max(max_hstep_, step);
      }
    }
  }
  prepare_simd();
}

void FineResampler::prepare_simd() {
  // 16-bit coefficients, 8 a phase (zero-padded), when every tap fits and no partial sum of
  // the 16-bit form can leave 32 bits.
  simd_ = false;
#if defined(__SSE2__)
  if (bank_.taps > 8) return;
  coef8_.assign(std::size_t(bank_.phases) * 8, 0);
  coef24_.assign(std::size_t(bank_.phases) * 72, 0);
  bias_.assign(std::size_t(bank_.phases), 0);
  for (int p = 0; p < bank_.phases; ++p) {
    std::int64_t sum = 0, abs_sum = 0;
    for (int k = 0; k < bank_.taps; ++k) {
      const std::int32_t c = bank_.phase(p)[k];
      if (c < -32768 || c > 32767) return;
      coef8_[std::size_t(p) * 8 + std::size_t(k)] = static_cast<std::int16_t>(c);
      for (int ch = 0; ch < 3; ++ch)
        coef24_[std::size_t(p) * 72 + std::size_t(24 * ch + 3 * k + ch)] = static_cast<std::int16_t>(c);
      sum += c;
      abs_sum += std::abs(c);
    }
    const std::int64_t bias = 32768 * sum + (1 << (bank_.frac_bits - 1));
    if (std::abs(bias) + 32768 * abs_sum > INT32_MAX) return;
    bias_[std::size_t(p)] = static_cast<std::int32_t>(bias);
  }
  simd_ = true;
#endif
}

std::pair<int, int> FineResampler::input_rows(int y) const { return rows_.at(std::size_t(y)); }

void FineResampler::vertical_row(int y, const std::uint16_t* const* rows, std::uint16_t* vert, int channels) const {
  const int first = rows_.at(std::size_t(y)).first, T = bank_.taps, last_row = mesh_.height - 1;
  const int total = mesh_.width * channels;
  const std::uint16_t* win[16];
  for (const VerticalRun& r : vruns_[std::size_t(y)]) {
    for (int k = 0; k < T; ++k)
      win[k] = rows[std::clamp(r.first_row + k, 0, last_row) - first] + std::ptrdiff_t(r.begin) * channels;
    int n = (r.end - r.begin) * channels;
    std::uint16_t* out = vert + std::ptrdiff_t(r.begin) * channels;
#if defined(__SSE2__)
    if (simd_) {
      // Whole groups of 8, the last one running past the run's end into the next run's
      // columns (runs go left to right, so the next run writes them again); never past the row.
      int n8 = (n + 7) & ~7;
      while (n8 > 0 && r.begin * channels + n8 > total) n8 -= 8;
      if (n8 > 0) {
        for (int k = T; k < 8; ++k) win[k] = win[0];  // coefficient 0
        vertical_run_sse2(win, coef8_.data() + std::size_t(r.phase) * 8, bias_[std::size_t(r.phase)],
                          bank_.frac_bits, n8, out);
        const int done = std::min(n8, n);
        for (int k = 0; k < T; ++k) win[k] += done;
        out += done;
        n -= done;
      }
    }
#endif
    if (T == 7)
      vertical_run<7>(win, bank_.phase(r.phase), T, bank_.frac_bits, n, out);
    else
      vertical_run<0>(win, bank_.phase(r.phase), T, bank_.frac_bits, n, out);
  }
}

void FineResampler::vertical_row(int y, const std::function<const std::uint16_t*(int)>& src_row,
                                 std::uint16_t* vert) const {
  const auto [first, last] = input_rows(y);
  std::vector<const std::uint16_t*> rows;
  for (int r = first; r <= last; ++r) rows.push_back(src_row(r));
  vertical_row(y, rows.data(), vert, 1);
}

void FineResampler::horizontal_row(int y, const std::uint16_t* vert, std::uint16_t* out, int channels) const {
  if (y < 0 || y >= mesh_.height) throw std::out_of_range("horizontal_row: row " + std::to_string(y));
  const std::size_t i = std::size_t(y) * mesh_.width;
  const std::int32_t* s = hstart_.data() + i;
  const std::uint8_t* p = hphase_.data() + i;
  const int w = mesh_.width;
#if defined(__SSE2__)
  if (simd_ && channels == 1) {
    // Groups of four pixels whose 8-sample loads stay inside the row; the rest scalar.
    const __m128i shift = _mm_cvtsi32_si128(bank_.frac_bits);
    int x = 0;
    while (x < w) {
      if (x + 4 <= w) {
        bool inside = true;
        for (int i = 0; i < 4; ++i) inside &= s[x + i] >= 0 && s[x + i] + 8 <= w;
        if (inside) {
          horizontal_x4_sse2(vert, s + x, p + x, coef8_.data(), bias_.data(), shift, out + x);
          x += 4;
          continue;
        }
      }
      horizontal_pixels<0, 1>(s, p, bank_, w, 1, vert, out, x, x + 1);
      ++x;
    }
    return;
  }
#endif
#if defined(__SSE2__)
  if (simd_ && channels == 3) {
    const __m128i shift = _mm_cvtsi32_si128(bank_.frac_bits);
    for (int x = 0; x < w; ++x) {
      if (s[x] >= 0 && s[x] + 8 <= w)
        horizontal_rgb_sse2(vert + std::ptrdiff_t(s[x]) * 3, coef24_.data() + std::size_t(p[x]) * 72,
                            bias_[p[x]], shift, x == w - 1, out + std::ptrdiff_t(x) * 3);
      else
        horizontal_pixels<0, 3>(s, p, bank_, w, 3, vert, out, x, x + 1);
    }
    return;
  }
#endif
  if (bank_.taps == 7 && channels == 1)
    horizontal_pixels<7, 1>(s, p, bank_, w, 1, vert, out, 0, w);
  else if (bank_.taps == 7 && channels == 3)
    horizontal_pixels<7, 3>(s, p, bank_, w, 3, vert, out, 0, w);
  else
    horizontal_pixels<0, 0>(s, p, bank_, w, channels, vert, out, 0, w);
}

void FineResampler::horizontal_row(int y, const std::uint16_t* vert, std::uint16_t* out) const {
  horizontal_row(y, vert, out, 1);
}

cv::Mat FineResampler::process(const cv::Mat& in) const {
  const int depth = in.depth(), channels = in.channels();
  if ((depth != CV_8U && depth != CV_16U) || (channels != 1 && channels != 3))
    throw std::invalid_argument("FineResampler::process: image type must be 8- or 16-bit, 1 or 3 channels");
  if (in.cols != mesh_.width || in.rows != mesh_.height)
    throw std::invalid_argument("FineResampler::process: image is " + std::to_string(in.cols) + "x" +
                                std::to_string(in.rows) + ", the mesh " + std::to_string(mesh_.width) + "x" +
                                std::to_string(mesh_.height));
  // Input rows are widened into a ring of lines_needed() rows (interleaved channels) as they
  // are first needed (the line buffer); a row's window never spans more than that, so its rows
  // never collide.  Nothing frame-sized is allocated but the result.
  const int w = mesh_.width, h = mesh_.height, L = lines_needed_, n = w * channels;
  std::vector<std::uint16_t> ring(std::size_t(L) * std::size_t(n));
  std::vector<int> slot_row(static_cast<std::size_t>(L), -1);
  std::vector<const std::uint16_t*> rows(static_cast<std::size_t>(h));
  std::vector<std::uint16_t> vert(static_cast<std::size_t>(n)), out_row(static_cast<std::size_t>(n));
  cv::Mat out(h, w, in.type());
  for (int y = 0; y < h; ++y) {
    const auto [first, last] = rows_[std::size_t(y)];
    for (int r = first; r <= last; ++r) {
      if (depth == CV_16U) {
        rows[std::size_t(r)] = in.ptr<std::uint16_t>(r);
        continue;
      }
      const std::size_t slot = std::size_t(r % L);
      std::uint16_t* dst = ring.data() + slot * std::size_t(n);
      rows[std::size_t(r)] = dst;
      if (slot_row[slot] == r) continue;
      slot_row[slot] = r;
      const std::uint8_t* src = in.ptr<std::uint8_t>(r);
      widen_8_to_16(src, dst, std::size_t(n));
    }
    vertical_row(y, rows.data() + first, vert.data(), channels);
    if (depth == CV_16U) {
      horizontal_row(y, vert.data(), out.ptr<std::uint16_t>(y), channels);
      continue;
    }
    horizontal_row(y, vert.data(), out_row.data(), channels);
    std::uint8_t* o = out.ptr<std::uint8_t>(y);
    narrow_16_to_8(out_row.data(), o, std::size_t(n));
  }
  return out;
}

}  // namespace lensvp::resampler
