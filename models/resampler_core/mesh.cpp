#include "resampler_core/mesh.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <opencv2/calib3d.hpp>

#include "core/magnification.h"
#include "fileio/safe_file.h"

namespace lensvp::resampler {

namespace {

// Aligning a coefficient to s5.16 (a multiply: a left shift of a negative value is undefined in C++17).
constexpr std::int32_t kD0Scale = 1 << (kDispFracBits - kD0FracBits);    // 2^12
constexpr std::int32_t kDC0Scale = 1 << (kDispFracBits - kDC0FracBits);  // 2^6

std::string fmt(double v) {
  std::ostringstream s;
  s << std::setprecision(6) << v;
  return s.str();
}

// round(v · 2^frac) checked against a signed field of `bits` bits.
std::int32_t quantise(double v, int bits, int frac, const char* what, int i, int j, Axis a) {
  const double scaled = std::round(v * std::ldexp(1.0, frac));
  const double lo = -std::ldexp(1.0, bits - 1), hi = std::ldexp(1.0, bits - 1) - 1;
  if (!(scaled >= lo && scaled <= hi))
    throw std::invalid_argument(std::string("mesh rectangle (") + std::to_string(i) + "," + std::to_string(j) + ") " +
                                (a == Axis::x ? "x" : "y") + ": " + what + " = " + fmt(v) +
                                " px does not fit its format (allowed " + fmt(std::ldexp(lo, -frac)) + " .. " +
                                fmt(std::ldexp(hi, -frac)) + ")");
  return static_cast<std::int32_t>(scaled);
}

// The running displacement at pixel (i, j) of a rectangle, s5.16 (the closed form of Algorithm 1).
std::int64_t direct(const RectCoeffs& c, std::int64_t i, std::int64_t j) {
  return std::int64_t(c.d0) * kD0Scale + i * (std::int64_t(c.dc0) * kDC0Scale) + j * (std::int64_t(c.dr) * kDC0Scale) +
         i * j * c.ddc;
}

RectCoeffs rect_coeffs(const DisplacementMesh& m, const std::vector<double>& nd, int i, int j, Axis a) {
  const double s = m.square;
  const double d00 = nd[m.node(i, j)], d10 = nd[m.node(i + 1, j)];
  const double d01 = nd[m.node(i, j + 1)], d11 = nd[m.node(i + 1, j + 1)];
  RectCoeffs c;
  c.d0 = quantise(d00, kD0Bits, kD0FracBits, "D0", i, j, a);
  c.dc0 = quantise((d10 - d00) / s, kDC0Bits, kDC0FracBits, "DC0", i, j, a);
  c.dr = quantise((d01 - d00) / s, kDC0Bits, kDC0FracBits, "DR", i, j, a);
  c.ddc = quantise((d11 - d10 - d01 + d00) / (s * s), kDDCBits, kDDCFracBits, "DDC", i, j, a);
  // The bilinear form reaches its extremes at the rectangle's corners.
  const int w = std::min(m.square, m.width - i * m.square), h = std::min(m.square, m.height - j * m.square);
  const std::int64_t lim = std::int64_t(1) << (kDispBits - 1);
  for (const auto& [ci, cj] : {std::pair<int, int>{0, 0}, {w - 1, 0}, {0, h - 1}, {w - 1, h - 1}}) {
    const std::int64_t d = direct(c, ci, cj);
    if (d < -lim || d >= lim)
      throw std::invalid_argument("mesh rectangle (" + std::to_string(i) + "," + std::to_string(j) + ") " +
                                  (a == Axis::x ? "x" : "y") + ": displacement " + fmt(std::ldexp(double(d), -16)) +
                                  " px at pixel (" + std::to_string(i * m.square + ci) + "," +
                                  std::to_string(j * m.square + cj) + ") does not fit s5.16 (|d| < 32 px)");
  }
  return c;
}

void check_raster(int width, int height, int square) {
  if (width < 1 || height < 1 || width > 4096 || height > 4096)
    throw std::invalid_argument("mesh raster " + std::to_string(width) + "x" + std::to_string(height) +
                                " is outside 1..4096 per side (coordinates are 12+4 bits)");
  if (square < 2 || square > 1024)
    throw std::invalid_argument("mesh square " + std::to_string(square) + " px is outside 2..1024");
}

double barrel_r2(const core::CorrectionConfig& cfg) {
  return double(core::norm_radius2_q2(cfg.width, cfg.height, cfg.norm)) / 4.0;
}

}  // namespace

core::CorrectionConfig default_lens() {
  core::CorrectionConfig cfg;
  cfg.width = kDefaultWidth;
  cfg.height = kDefaultHeight;
  cfg.k = kDefaultBarrelK;
  return cfg;
}

DisplacementMesh mesh_from_nodes(int width, int height, int square, std::vector<double> node_dx,
                                 std::vector<double> node_dy) {
  check_raster(width, height, square);
  DisplacementMesh m;
  m.width = width;
  m.height = height;
  m.square = square;
  m.cols = (width + square - 1) / square;
  m.rows = (height + square - 1) / square;
  const std::size_t n = std::size_t(m.cols + 1) * std::size_t(m.rows + 1);
  if (node_dx.size() != n || node_dy.size() != n)
    throw std::invalid_argument("mesh of " + std::to_string(m.cols) + "x" + std::to_string(m.rows) +
                                " rectangles needs " + std::to_string(n) + " nodes, got " +
                                std::to_string(node_dx.size()));
  for (std::size_t k = 0; k < n; ++k)
    if (!std::isfinite(node_dx[k]) || !std::isfinite(node_dy[k]))
      throw std::invalid_argument("mesh node " + std::to_string(k) + " is not a finite number");
  m.node_dx = std::move(node_dx);
  m.node_dy = std::move(node_dy);
  m.coeff_x.reserve(std::size_t(m.cols) * m.rows);
  m.coeff_y.reserve(std::size_t(m.cols) * m.rows);
  for (int j = 0; j < m.rows; ++j)
    for (int i = 0; i < m.cols; ++i) {
      m.coeff_x.push_back(rect_coeffs(m, m.node_dx, i, j, Axis::x));
      m.coeff_y.push_back(rect_coeffs(m, m.node_dy, i, j, Axis::y));
    }
  return m;
}

ExactMap exact_barrel_map(const core::CorrectionConfig& cfg, int width, int height) {
  const core::PipelineParams p = core::make_pipeline_params(cfg);  // validates; same rounded centre
  const double cx = p.cx2 / 2.0, cy = p.cy2 / 2.0, r2 = barrel_r2(cfg);
  ExactMap e;
  e.width = width;
  e.height = height;
  e.dx.resize(std::size_t(width) * height);
  e.dy.resize(e.dx.size());
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const double xu = x - cx, yu = y - cy;
      const double mag = core::magnification_exact(cfg.k * (xu * xu + yu * yu) / r2);
      const std::size_t i = std::size_t(y) * width + x;
      e.dx[i] = xu * (mag - 1.0);  // (cx + xu·M) - x
      e.dy[i] = yu * (mag - 1.0);
    }
  return e;
}

ExactMap exact_camera_map(const cv::Mat& camera_matrix, const cv::Mat& dist_coeffs, cv::Size size) {
  if (camera_matrix.rows != 3 || camera_matrix.cols != 3)
    throw std::invalid_argument("camera matrix must be 3x3, got " + std::to_string(camera_matrix.rows) + "x" +
                                std::to_string(camera_matrix.cols));
  const int nd = int(dist_coeffs.total());
  if (!(nd == 4 || nd == 5 || nd == 8 || nd == 12 || nd == 14))
    throw std::invalid_argument("distortion coefficients: " + std::to_string(nd) +
                                " values, allowed 4, 5, 8, 12 or 14 (k1 k2 p1 p2 [k3 ...])");
  cv::Mat k64, d64, mx, my;
  camera_matrix.convertTo(k64, CV_64F);
  dist_coeffs.reshape(1, 1).convertTo(d64, CV_64F);
  cv::initUndistortRectifyMap(k64, d64, cv::Mat(), k64, size, CV_32FC1, mx, my);
  ExactMap e;
  e.width = size.width;
  e.height = size.height;
  e.dx.resize(std::size_t(size.area()));
  e.dy.resize(e.dx.size());
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const std::size_t i = std::size_t(y) * size.width + x;
      e.dx[i] = double(mx.at<float>(y, x)) - x;
      e.dy[i] = double(my.at<float>(y, x)) - y;
    }
  return e;
}

DisplacementMesh mesh_from_map(const ExactMap& e, int width, int height, int square) {
  check_raster(width, height, square);
  const int cols = (width + square - 1) / square, rows = (height + square - 1) / square;
  if (e.width < cols * square + 1 || e.height < rows * square + 1)
    throw std::invalid_argument("exact map " + std::to_string(e.width) + "x" + std::to_string(e.height) +
                                " does not reach the last mesh node");
  std::vector<double> dx, dy;
  for (int j = 0; j <= rows; ++j)
    for (int i = 0; i <= cols; ++i) {
      const std::size_t k = std::size_t(j * square) * e.width + std::size_t(i * square);
      dx.push_back(e.dx[k]);
      dy.push_back(e.dy[k]);
    }
  return mesh_from_nodes(width, height, square, std::move(dx), std::move(dy));
}

DisplacementMesh mesh_from_barrel(const core::CorrectionConfig& cfg, int square) {
  check_raster(cfg.width, cfg.height, square);
  const core::PipelineParams p = core::make_pipeline_params(cfg);
  const double cx = p.cx2 / 2.0, cy = p.cy2 / 2.0, r2 = barrel_r2(cfg);
  const int cols = (cfg.width + square - 1) / square, rows = (cfg.height + square - 1) / square;
  std::vector<double> dx, dy;
  for (int j = 0; j <= rows; ++j)
    for (int i = 0; i <= cols; ++i) {
      const double xu = i * square - cx, yu = j * square - cy;
      const double mag = core::magnification_exact(cfg.k * (xu * xu + yu * yu) / r2);
      dx.push_back(xu * (mag - 1.0));
      dy.push_back(yu * (mag - 1.0));
    }
  return mesh_from_nodes(cfg.width, cfg.height, square, std::move(dx), std::move(dy));
}

DisplacementMesh mesh_from_camera(const cv::Mat& camera_matrix, const cv::Mat& dist_coeffs, cv::Size size,
                                  int square) {
  check_raster(size.width, size.height, square);
  const int cols = (size.width + square - 1) / square, rows = (size.height + square - 1) / square;
  return mesh_from_map(exact_camera_map(camera_matrix, dist_coeffs, {cols * square + 1, rows * square + 1}),
                       size.width, size.height, square);
}

void displacement_row(const DisplacementMesh& m, Axis axis, int y, std::int32_t* d) {
  const int j = y / m.square, jr = y % m.square;
  const RectCoeffs* c = m.coeffs(axis).data() + std::size_t(j) * m.cols;
  for (int i = 0; i < m.cols; ++i) {
    // Lines 2-3 and 10-11 of Algorithm 1, brought down to row jr of the rectangle.
    std::int32_t dor = c[i].d0 * kD0Scale, dc = c[i].dc0 * kDC0Scale;
    for (int r = 0; r < jr; ++r) {
      dor += c[i].dr * kDC0Scale;
      dc += c[i].ddc;
    }
    // Lines 5-9: one addition per pixel.
    const int x0 = i * m.square, x1 = std::min(m.width, x0 + m.square);
    std::int32_t dd = dor;
    for (int x = x0; x < x1; ++x) {
      d[x] = dd;
      dd += dc;
    }
  }
}

MeshError mesh_error(const DisplacementMesh& m, const ExactMap& e) {
  if (e.width < m.width || e.height < m.height)
    throw std::invalid_argument("exact map smaller than the mesh raster");
  MeshError r;
  std::vector<std::int32_t> rx(static_cast<std::size_t>(m.width)), ry(static_cast<std::size_t>(m.width));
  double sum2 = 0;
  for (int y = 0; y < m.height; ++y) {
    displacement_row(m, Axis::x, y, rx.data());
    displacement_row(m, Axis::y, y, ry.data());
    const int j = y / m.square;
    const double v = double(y - j * m.square) / m.square;
    for (int x = 0; x < m.width; ++x) {
      const std::size_t k = std::size_t(y) * e.width + x;
      const double mx = std::ldexp(double(rx[x]), -16), my = std::ldexp(double(ry[x]), -16);
      const double err = std::hypot(mx - e.dx[k], my - e.dy[k]);
      sum2 += err * err;
      if (err > r.worst_px) {
        r.worst_px = err;
        r.worst_x = x;
        r.worst_y = y;
      }
      r.max_abs_dx = std::max(r.max_abs_dx, std::abs(mx));
      r.max_abs_dy = std::max(r.max_abs_dy, std::abs(my));
      const int i = x / m.square;
      const double u = double(x - i * m.square) / m.square;
      auto bil = [&](const std::vector<double>& nd) {
        return (1 - u) * (1 - v) * nd[m.node(i, j)] + u * (1 - v) * nd[m.node(i + 1, j)] +
               (1 - u) * v * nd[m.node(i, j + 1)] + u * v * nd[m.node(i + 1, j + 1)];
      };
      r.worst_bilinear_px =
          std::max(r.worst_bilinear_px, std::hypot(bil(m.node_dx) - e.dx[k], bil(m.node_dy) - e.dy[k]));
    }
  }
  r.rms_px = std::sqrt(sum2 / (double(m.width) * m.height));
  return r;
}

std::pair<double, double> max_displacement(const DisplacementMesh& m) {
  std::vector<std::int32_t> d(static_cast<std::size_t>(m.width));
  std::int32_t mx = 0, my = 0;
  for (int y = 0; y < m.height; ++y) {
    displacement_row(m, Axis::x, y, d.data());
    for (std::int32_t v : d) mx = std::max(mx, v < 0 ? -v : v);
    displacement_row(m, Axis::y, y, d.data());
    for (std::int32_t v : d) my = std::max(my, v < 0 ? -v : v);
  }
  return {std::ldexp(double(mx), -kDispFracBits), std::ldexp(double(my), -kDispFracBits)};
}

// ---- mesh file -------------------------------------------------------------------------------

void write_mesh(const std::string& path, const DisplacementMesh& m) {
  try {
    fileio::write_file(path, mesh_file_text(m));
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(std::string("mesh file: ") + e.what());
  }
}

std::string mesh_file_text(const DisplacementMesh& m) {
  std::ostringstream out;
  out << "lensvp-mesh 1\n"
      << "# node displacements in px (input = output + d), nodes at (i*square, j*square), row-major\n"
      << "width " << m.width << "\nheight " << m.height << "\nsquare " << m.square << "\n"
      << "nodes " << (m.cols + 1) << " " << (m.rows + 1) << "\n"
      << std::setprecision(17);
  for (int j = 0; j <= m.rows; ++j)
    for (int i = 0; i <= m.cols; ++i) out << m.node_dx[m.node(i, j)] << " " << m.node_dy[m.node(i, j)] << "\n";
  return out.str();
}

DisplacementMesh read_mesh(const std::string& path) {
  fileio::LineReader in(path, "mesh file", kMaxMeshFileBytes);
  int line_no = 0;
  std::string line;
  auto next = [&](std::istringstream& s) {
    while (in.next(line)) {
      line_no = in.line_no();
      const auto hash = line.find('#');
      if (hash != std::string::npos) line.resize(hash);
      if (line.find_first_not_of(" \t\r") != std::string::npos) {
        s = std::istringstream(line);
        return true;
      }
    }
    return false;
  };
  auto bad = [&](const std::string& what) {
    return std::invalid_argument(path + ":" + std::to_string(line_no) + ": " + what);
  };
  std::istringstream s;
  std::string word;
  int version = 0;
  if (!next(s) || !(s >> word >> version) || word != "lensvp-mesh" || version != 1)
    throw bad("not a mesh file (first line must be 'lensvp-mesh 1')");
  auto keyed = [&](const char* key) {
    int v = 0;
    std::string w;
    if (!next(s) || !(s >> w >> v) || w != key || (s >> w)) throw bad(std::string("expected '") + key + " N'");
    return v;
  };
  const int width = keyed("width"), height = keyed("height"), square = keyed("square");
  int nc = 0, nr = 0;
  if (!next(s) || !(s >> word >> nc >> nr) || word != "nodes" || (s >> word)) throw bad("expected 'nodes COLS ROWS'");
  check_raster(width, height, square);
  const int cols = (width + square - 1) / square, rows = (height + square - 1) / square;
  if (nc != cols + 1 || nr != rows + 1)
    throw bad("nodes " + std::to_string(nc) + " " + std::to_string(nr) + " do not match " + std::to_string(width) +
              "x" + std::to_string(height) + " at square " + std::to_string(square) + " (expected " +
              std::to_string(cols + 1) + " " + std::to_string(rows + 1) + ")");
  std::vector<double> dx, dy;
  for (int k = 0; k < nc * nr; ++k) {
    double a = 0, b = 0;
    if (!next(s)) throw bad("file ends after " + std::to_string(k) + " of " + std::to_string(nc * nr) + " nodes");
    if (!(s >> a >> b) || (s >> word) || !std::isfinite(a) || !std::isfinite(b))
      throw bad("expected 'DX DY' (two finite numbers, px)");
    dx.push_back(a);
    dy.push_back(b);
  }
  std::istringstream rest;
  if (next(rest)) throw bad("unexpected text after the last node");
  return mesh_from_nodes(width, height, square, std::move(dx), std::move(dy));
}

}  // namespace lensvp::resampler
