#include "resampler_core/fine_resampler.h"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "resampler_core/fine_resampler_simd.h"

namespace lensvp::resampler {

namespace {

using simd::scalar::round_clamp;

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
    vrun_rows_.emplace_back(y + lo, y + lo);
    for (const VerticalRun& run : runs)
      vrun_rows_.back() = {std::min(vrun_rows_.back().first, run.first_row), std::max(vrun_rows_.back().second, run.first_row)};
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
  // 16-bit coefficients, 8 or 16 a phase (zero-padded), when every tap fits int16 and no
  // partial sum of the flipped-sample form can leave 32 bits.
  simd_ = false;
  if (bank_.taps > 16) return;
  const int K = bank_.taps <= 8 ? 8 : 16;
  coef16_.assign(std::size_t(bank_.phases) * std::size_t(K), 0);
  bias_.assign(std::size_t(bank_.phases), 0);
  for (int p = 0; p < bank_.phases; ++p) {
    std::int64_t sum = 0, abs_sum = 0;
    for (int k = 0; k < bank_.taps; ++k) {
      const std::int32_t c = bank_.phase(p)[k];
      if (c < -32768 || c > 32767) return;
      coef16_[std::size_t(p) * std::size_t(K) + std::size_t(k)] = static_cast<std::int16_t>(c);
      sum += c;
      abs_sum += std::abs(c);
    }
    const std::int64_t bias = 32768 * sum + (1 << (bank_.frac_bits - 1));
    if (std::abs(bias) + 32768 * abs_sum > INT32_MAX) return;
    bias_[std::size_t(p)] = static_cast<std::int32_t>(bias);
  }
  pairs_.resize(coef16_.size() / 2);
  for (std::size_t j = 0; j < pairs_.size(); ++j)
    pairs_[j] = std::int32_t((std::uint32_t(std::uint16_t(coef16_[2 * j + 1])) << 16) | std::uint16_t(coef16_[2 * j]));
  uniform_bias_ = std::all_of(bias_.begin(), bias_.end(), [&](std::int32_t b) { return b == bias_[0]; });
  simd_ = true;
}

simd::Bank16 FineResampler::bank16() const {
  simd::Bank16 b;
  b.taps = bank_.taps;
  b.width = bank_.taps <= 8 ? 8 : 16;
  b.frac_bits = bank_.frac_bits;
  b.coef = coef16_.data();
  b.pairs = pairs_.data();
  b.bias = bias_.data();
  b.uniform_bias = uniform_bias_;
  b.coef32 = bank_.coeffs.data();
  return b;
}

void widen_8_to_16(const std::uint8_t* in, std::uint16_t* out, std::size_t n) { simd::widen_8_to_16(in, out, n); }
void narrow_16_to_8(const std::uint16_t* in, std::uint8_t* out, std::size_t n) { simd::narrow_16_to_8(in, out, n); }

std::pair<int, int> FineResampler::input_rows(int y) const { return rows_.at(std::size_t(y)); }

void FineResampler::vertical_row(int y, const std::uint16_t* const* rows, std::uint16_t* vert, int channels) const {
  const auto& runs = vruns_.at(std::size_t(y));
  const auto [first, last] = rows_[std::size_t(y)];
  const auto [lo, hi] = vrun_rows_[std::size_t(y)];
  if (!simd_ || !simd::vertical_row(runs.data(), runs.size(), lo, hi, rows, first, last, mesh_.height - 1, channels,
                                    mesh_.width * channels, bank16(), vert))
    vertical_row_reference(y, rows, vert, channels);
}

void FineResampler::vertical_row_reference(int y, const std::uint16_t* const* rows, std::uint16_t* vert,
                                           int channels) const {
  const int first = rows_.at(std::size_t(y)).first, T = bank_.taps, last_row = mesh_.height - 1;
  const std::uint16_t* win[16];
  for (const VerticalRun& r : vruns_[std::size_t(y)]) {
    for (int k = 0; k < T; ++k)
      win[k] = rows[std::clamp(r.first_row + k, 0, last_row) - first] + std::ptrdiff_t(r.begin) * channels;
    const int n = (r.end - r.begin) * channels;
    std::uint16_t* out = vert + std::ptrdiff_t(r.begin) * channels;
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
  const std::size_t i = std::size_t(y) * std::size_t(mesh_.width);
  if (!simd_ ||
      !simd::horizontal_row(vert, mesh_.width, channels, hstart_.data() + i, hphase_.data() + i, bank16(), out))
    horizontal_row_reference(y, vert, out, channels);
}

void FineResampler::horizontal_row_reference(int y, const std::uint16_t* vert, std::uint16_t* out,
                                             int channels) const {
  if (y < 0 || y >= mesh_.height) throw std::out_of_range("horizontal_row: row " + std::to_string(y));
  const std::size_t i = std::size_t(y) * mesh_.width;
  const std::int32_t* s = hstart_.data() + i;
  const std::uint8_t* p = hphase_.data() + i;
  const int w = mesh_.width;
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
