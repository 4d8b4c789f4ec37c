#include "correction.h"

#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace lensvp::core {

const char* to_string(InterpVariant v) {
  switch (v) {
    case InterpVariant::four: return "four";
    case InterpVariant::cache1: return "cache1";
    default: return "cache2";
  }
}

InterpVariant interp_variant_from_string(const std::string& s) {
  if (s == "four") return InterpVariant::four;
  if (s == "cache1") return InterpVariant::cache1;
  if (s == "cache2") return InterpVariant::cache2;
  throw std::invalid_argument("interpolator '" + s + "' is not one of: four, cache1, cache2");
}

InterpCounters& InterpCounters::operator+=(const InterpCounters& o) {
  output_pixels += o.output_pixels;
  framestore_reads += o.framestore_reads;
  blanking_reads += o.blanking_reads;
  priming_reads += o.priming_reads;
  cache_reads += o.cache_reads;
  cache_writes += o.cache_writes;
  for (int i = 0; i < kScenarioSlots; ++i) {
    scenario[std::size_t(i)] += o.scenario[std::size_t(i)];
    three_point_by_scenario[std::size_t(i)] += o.three_point_by_scenario[std::size_t(i)];
  }
  three_point_pixels += o.three_point_pixels;
  degraded_pixels += o.degraded_pixels;
  cache_alias_errors += o.cache_alias_errors;
  lookahead_stalls += o.lookahead_stalls;
  return *this;
}

InterpCounters& InterpCounters::operator-=(const InterpCounters& o) {
  output_pixels -= o.output_pixels;
  framestore_reads -= o.framestore_reads;
  blanking_reads -= o.blanking_reads;
  priming_reads -= o.priming_reads;
  cache_reads -= o.cache_reads;
  cache_writes -= o.cache_writes;
  for (int i = 0; i < kScenarioSlots; ++i) {
    scenario[std::size_t(i)] -= o.scenario[std::size_t(i)];
    three_point_by_scenario[std::size_t(i)] -= o.three_point_by_scenario[std::size_t(i)];
  }
  three_point_pixels -= o.three_point_pixels;
  degraded_pixels -= o.degraded_pixels;
  cache_alias_errors -= o.cache_alias_errors;
  lookahead_stalls -= o.lookahead_stalls;
  return *this;
}

namespace {

template <int C>
CorrectionResult correct_channels(const cv::Mat& in, const PipelineParams& p, InterpVariant variant,
                                  const MagnificationLut& lut) {
  const DistortionPipeline pipe(p, lut.table().data());
  Interpolator<C> interp(variant, p.width, p.height, p.frac_bits);
  MatReader<C> reader{&in};
  CorrectionResult r;
  r.image.create(in.size(), in.type());
  std::vector<Coord> line(std::size_t(p.width));
  interp.begin_frame();
  pipe.scanline(0, line.data());
  interp.prime(line.data(), p.width, reader);
  for (int y = 0; y < p.height; ++y) {
    pipe.scanline(y, line.data());
    interp.scanline(line.data(), p.width, r.image.ptr<std::uint8_t>(y), reader);
  }
  r.counters = interp.counters();
  return r;
}

void require_8bit(const cv::Mat& in) {
  if (in.empty() || in.depth() != CV_8U || (in.channels() != 1 && in.channels() != 3))
    throw std::invalid_argument("image must be 8-bit grey or 8-bit 3-channel colour");
}

}  // namespace

CorrectionResult correct_image(const cv::Mat& in, CorrectionConfig cfg, InterpVariant variant,
                               const MagnificationLut& lut) {
  require_8bit(in);
  cfg.width = in.cols;
  cfg.height = in.rows;
  const PipelineParams p = make_pipeline_params(cfg);
  const cv::Mat src = in.isContinuous() ? in : in.clone();
  return in.channels() == 1 ? correct_channels<1>(src, p, variant, lut)
                            : correct_channels<3>(src, p, variant, lut);
}

cv::Mat reference_remap(const cv::Mat& in, CorrectionConfig cfg) {
  require_8bit(in);
  cfg.width = in.cols;
  cfg.height = in.rows;
  std::vector<float> mx, my;
  float_mapping(cfg, mx, my);
  const cv::Mat map_x(in.rows, in.cols, CV_32F, mx.data()), map_y(in.rows, in.cols, CV_32F, my.data());
  cv::Mat out;
  cv::remap(in, out, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return out;
}

Quality compare(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) throw std::invalid_argument("compare: images differ in size or type");
  return {cv::PSNR(a, b), static_cast<int>(cv::norm(a, b, cv::NORM_INF))};
}

cv::Mat barrel_distort(const cv::Mat& undistorted, CorrectionConfig cfg) {
  require_8bit(undistorted);
  cfg.width = undistorted.cols;
  cfg.height = undistorted.rows;
  const PipelineParams p = make_pipeline_params(cfg);
  const double cx = p.cx2 / 2.0, cy = p.cy2 / 2.0;
  const double r2 = norm_radius2_q2(cfg.width, cfg.height, cfg.norm) / 4.0;
  cv::Mat map_x(cfg.height, cfg.width, CV_32F), map_y(cfg.height, cfg.width, CV_32F);
  for (int y = 0; y < cfg.height; ++y)
    for (int x = 0; x < cfg.width; ++x) {
      const double xd = x - cx, yd = y - cy;
      const double g = 1.0 + cfg.k * (xd * xd + yd * yd) / r2;  // r_u / r_d
      map_x.at<float>(y, x) = static_cast<float>(cx + xd * g);
      map_y.at<float>(y, x) = static_cast<float>(cy + yd * g);
    }
  cv::Mat out;
  cv::remap(undistorted, out, map_x, map_y, cv::INTER_CUBIC, cv::BORDER_REPLICATE);
  return out;
}

cv::Mat test_pattern_still(int width, int height) {
  if (width < 16 || height < 16) throw std::invalid_argument("test pattern needs at least 16x16");
  cv::Mat img(height, width, CV_8UC3);
  // Colour bars (75 % BT.601-style), a horizontal ramp in the bottom eighth.
  static const cv::Vec3b bars[8] = {{191, 191, 191}, {0, 191, 191}, {191, 191, 0}, {0, 191, 0},
                                    {191, 0, 191},   {0, 0, 191},   {191, 0, 0},   {16, 16, 16}};
  // (One row of each, copied down.)
  cv::Mat bar_row(1, width, CV_8UC3), ramp_row(1, width, CV_8UC3);
  for (int x = 0; x < width; ++x) {
    bar_row.at<cv::Vec3b>(0, x) = bars[x * 8 / width];
    ramp_row.at<cv::Vec3b>(0, x) = cv::Vec3b::all(static_cast<std::uint8_t>(x * 255 / (width - 1)));
  }
  for (int y = 0; y < height; ++y) (y < height * 7 / 8 ? bar_row : ramp_row).copyTo(img.row(y));
  // A grid of white lines every 1/16 of the width (square cells), which barrel distortion bends.
  const int step = std::max(4, width / 16);
  const int ox = (width / 2) % step, oy = (height / 2) % step;
  for (int x = ox; x < width; x += step) cv::line(img, {x, 0}, {x, height - 1}, cv::Scalar::all(255), 2, cv::LINE_AA);
  for (int y = oy; y < height; y += step) cv::line(img, {0, y}, {width - 1, y}, cv::Scalar::all(255), 2, cv::LINE_AA);
  return img;
}

cv::Mat test_pattern(int width, int height, int channels, int frame_index) {
  if (channels != 1 && channels != 3) throw std::invalid_argument("test pattern has 1 or 3 channels");
  cv::Mat img = test_pattern_still(width, height);
  draw_frame_marker(img, frame_index);
  if (channels == 1) cv::cvtColor(img, img, cv::COLOR_BGR2GRAY);
  return img;
}

void draw_frame_marker(cv::Mat& img, int frame_index) {
  // A red bar through the middle half of the rows, 7 px further right each frame across the
  // middle three quarters of the width: inside any centred capture window (rc100 keeps the
  // centre 640x480 of PAL's 720x576), so every input frame looks different and a torn frame
  // shows the bar broken where the bank changed.
  const cv::Rect r = frame_marker_rect(img.size(), frame_index);
  cv::rectangle(img, r.tl(), r.br() - cv::Point(1, 1), cv::Scalar(0, 0, 255), cv::FILLED);
}

cv::Rect frame_marker_rect(cv::Size image, int frame_index) {
  const int w = std::max(4, image.width / 40), span = std::max(1, image.width * 3 / 4 - w);
  const int mx = image.width / 8 + (frame_index * 7) % span;
  return cv::Rect(cv::Point(mx, image.height / 4), cv::Point(mx + w, image.height * 3 / 4 + 1)) &
         cv::Rect(0, 0, image.width, image.height);
}

}  // namespace lensvp::core
