// The displacement mesh: Table 1 formats, Algorithm 1, the mesh sources and the mesh file.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include <opencv2/calib3d.hpp>

#include "core/mapping.h"
#include "resampler_core/mesh.h"

using namespace lensvp;
using namespace lensvp::resampler;

namespace {

// A mesh with random node displacements inside the formats (smooth enough for DC0/DR/DDC).
DisplacementMesh random_mesh(int w, int h, int sq, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  const int cols = (w + sq - 1) / sq, rows = (h + sq - 1) / sq;
  std::vector<double> dx, dy;
  for (int j = 0; j <= rows; ++j)
    for (int i = 0; i <= cols; ++i) {
      dx.push_back(5.0 * std::sin(0.3 * i + 0.2 * j) + u(rng) * sq * 0.3);
      dy.push_back(-4.0 * std::cos(0.25 * i - 0.4 * j) + u(rng) * sq * 0.3);
    }
  return mesh_from_nodes(w, h, sq, dx, dy);
}

std::int64_t direct(const RectCoeffs& c, int i, int j) {
  return std::int64_t(c.d0) * 4096 + std::int64_t(i) * c.dc0 * 64 + std::int64_t(j) * c.dr * 64 +
         std::int64_t(i) * j * c.ddc;
}

void expect_algorithm1_is_bilinear(const DisplacementMesh& m) {
  std::vector<std::int32_t> d(static_cast<std::size_t>(m.width));
  for (Axis a : {Axis::x, Axis::y})
    for (int y = 0; y < m.height; ++y) {
      displacement_row(m, a, y, d.data());
      for (int x = 0; x < m.width; ++x) {
        const RectCoeffs& c = m.coeffs(a)[std::size_t(y / m.square) * m.cols + std::size_t(x / m.square)];
        ASSERT_EQ(d[std::size_t(x)], direct(c, x % m.square, y % m.square)) << "pixel " << x << "," << y;
      }
    }
}

}  // namespace

TEST(Mesh, Algorithm1EqualsDirectBilinearOfTheQuantisedCoefficientsAtEveryPixel) {
  expect_algorithm1_is_bilinear(mesh_from_barrel(default_lens(), 64));
  expect_algorithm1_is_bilinear(random_mesh(300, 200, 32, 7));  // partial rectangles, both signs of DDC
}

TEST(Mesh, CoefficientsAreTheNodesInTable1Formats) {
  const DisplacementMesh m = random_mesh(256, 128, 64, 3);
  for (int j = 0; j < m.rows; ++j)
    for (int i = 0; i < m.cols; ++i) {
      const RectCoeffs& c = m.coeff_x[std::size_t(j) * m.cols + i];
      const double d00 = m.node_dx[m.node(i, j)], d10 = m.node_dx[m.node(i + 1, j)];
      const double d01 = m.node_dx[m.node(i, j + 1)], d11 = m.node_dx[m.node(i + 1, j + 1)];
      EXPECT_EQ(c.d0, std::lround(d00 * 16));
      EXPECT_EQ(c.dc0, std::lround((d10 - d00) / 64 * 1024));
      EXPECT_EQ(c.dr, std::lround((d01 - d00) / 64 * 1024));
      EXPECT_EQ(c.ddc, std::lround((d11 - d10 - d01 + d00) / (64.0 * 64) * 65536));
    }
  EXPECT_EQ(m.memory_bits(), 2LL * 4 * 2 * 41);
}

TEST(Mesh, ValuesOutsideTheFormatsAreRefused) {
  const std::size_t n = 3 * 3;  // 128 x 128 at square 64
  auto mesh = [&](double all_dx, std::size_t node, double node_dx, double node_dy) {
    std::vector<double> dx(n, all_dx), dy(n, 0.0);
    dx[node] = node_dx;
    dy[node] = node_dy;
    return mesh_from_nodes(128, 128, 64, dx, dy);
  };
  EXPECT_NO_THROW(mesh(31.9, 0, 31.9, 0));
  try {
    mesh(32.0, 0, 32.0, 0);
    FAIL() << "a 32 px displacement fits no s5.4 D0";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("D0"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("31.9375"), std::string::npos) << e.what();
  }
  try {
    mesh(0, 1, 20.0, 0);  // 20 px over 64 px: DC0 = 0.3125
    FAIL() << "DC0 beyond 0.25 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("DC0"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("0.25"), std::string::npos) << e.what();
  }
  try {
    mesh(0, 3, 0, -17.0);  // node (0,1): DR = -0.27 on y
    FAIL() << "DR beyond -0.25 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(") y: DR"), std::string::npos) << e.what();
  }
  EXPECT_THROW(mesh_from_nodes(128, 128, 64, std::vector<double>(8, 0.0), std::vector<double>(8, 0.0)),
               std::invalid_argument);  // wrong node count
  EXPECT_THROW(mesh_from_nodes(128, 128, 1, {}, {}), std::invalid_argument);  // square
}

TEST(Mesh, BarrelNodesAreTheExactMapping) {
  const auto cfg = default_lens();
  const DisplacementMesh m = mesh_from_barrel(cfg, 64);
  EXPECT_EQ(m.cols, 20);
  EXPECT_EQ(m.rows, 12);  // 720 / 64 = 11.25: the last nodes sit below the image
  std::vector<float> mx, my;
  core::float_mapping(cfg, mx, my);
  for (int j = 0; j * 64 < cfg.height; ++j)
    for (int i = 0; i * 64 < cfg.width; ++i) {
      const std::size_t p = std::size_t(j * 64) * cfg.width + std::size_t(i * 64);
      EXPECT_NEAR(m.node_dx[m.node(i, j)], mx[p] - i * 64.0, 1e-3);
      EXPECT_NEAR(m.node_dy[m.node(i, j)], my[p] - j * 64.0, 1e-3);
    }
}

TEST(Mesh, DefaultLensStaysInsideThe31LineBufferAndMeshErrorIsSmall) {
  const auto cfg = default_lens();
  const ExactMap exact = exact_barrel_map(cfg, cfg.width, cfg.height);
  const MeshError e = mesh_error(mesh_from_barrel(cfg, 64), exact);
  EXPECT_LT(e.max_abs_dy, 12.0);  // the paper's +-12 px
  EXPECT_GT(e.max_abs_dy, 9.0);   // and a real correction
  EXPECT_LT(e.worst_px, 0.2);     // the bound README states for the default
  EXPECT_LT(e.rms_px, 0.08);
  EXPECT_LE(e.worst_bilinear_px, e.worst_px + 1.0 / 32);
}

TEST(Mesh, ErrorDecreasesWithSmallerSquares) {
  const auto cfg = default_lens();
  const ExactMap exact = exact_barrel_map(cfg, cfg.width, cfg.height);
  double prev_worst = 1e9, prev_rms = 1e9, prev_bil = 1e9;
  for (int sq : {128, 64, 32, 16}) {
    const MeshError e = mesh_error(mesh_from_barrel(cfg, sq), exact);
    EXPECT_LT(e.worst_px, prev_worst) << sq;
    EXPECT_LT(e.rms_px, prev_rms) << sq;
    EXPECT_LT(e.worst_bilinear_px, prev_bil / 3) << sq;  // bilinear error ~ square^2
    prev_worst = e.worst_px;
    prev_rms = e.rms_px;
    prev_bil = e.worst_bilinear_px;
  }
}

TEST(Mesh, CameraModelNodesAreOpenCVsUndistortMap) {
  const cv::Mat k = (cv::Mat_<double>(3, 3) << 1000, 0, 639.5, 0, 1000, 359.5, 0, 0, 1);
  const cv::Mat dist = (cv::Mat_<double>(1, 5) << -0.06, 0.02, 0.0005, -0.0003, 0.0);
  const DisplacementMesh m = mesh_from_camera(k, dist, {1280, 720}, 64);
  cv::Mat mx, my;
  cv::initUndistortRectifyMap(k, dist, cv::Mat(), k, {1280, 720}, CV_32FC1, mx, my);
  for (int j = 0; j * 64 < 720; ++j)
    for (int i = 0; i * 64 < 1280; ++i) {
      EXPECT_NEAR(m.node_dx[m.node(i, j)], mx.at<float>(j * 64, i * 64) - i * 64, 1e-4);
      EXPECT_NEAR(m.node_dy[m.node(i, j)], my.at<float>(j * 64, i * 64) - j * 64, 1e-4);
    }
  const MeshError e = mesh_error(m, exact_camera_map(k, dist, {1280, 720}));
  EXPECT_GT(e.max_abs_dx, 5.0);
  EXPECT_LT(e.worst_px, 0.5);
  // No distortion: no displacement.
  const DisplacementMesh zero = mesh_from_camera(k, cv::Mat::zeros(1, 5, CV_64F), {1280, 720}, 64);
  for (const RectCoeffs& c : zero.coeff_x) EXPECT_EQ(c.d0 | c.dc0 | c.dr | c.ddc, 0);
  EXPECT_THROW(mesh_from_camera(k, cv::Mat::zeros(1, 3, CV_64F), {1280, 720}, 64), std::invalid_argument);
}

TEST(MeshFile, RoundTripIsExact) {
  const DisplacementMesh m = random_mesh(300, 200, 32, 11);
  const auto path = std::filesystem::temp_directory_path() / "lensvp_mesh_roundtrip.txt";
  write_mesh(path.string(), m);
  const DisplacementMesh r = read_mesh(path.string());
  EXPECT_EQ(r.width, m.width);
  EXPECT_EQ(r.height, m.height);
  EXPECT_EQ(r.square, m.square);
  EXPECT_EQ(r.node_dx, m.node_dx);  // bit-exact doubles
  EXPECT_EQ(r.node_dy, m.node_dy);
  ASSERT_EQ(r.coeff_x.size(), m.coeff_x.size());
  for (std::size_t i = 0; i < m.coeff_x.size(); ++i) {
    EXPECT_EQ(r.coeff_x[i].d0, m.coeff_x[i].d0);
    EXPECT_EQ(r.coeff_x[i].ddc, m.coeff_x[i].ddc);
    EXPECT_EQ(r.coeff_y[i].dc0, m.coeff_y[i].dc0);
    EXPECT_EQ(r.coeff_y[i].dr, m.coeff_y[i].dr);
  }
  std::filesystem::remove(path);
}

TEST(MeshFile, BadFilesNameTheLine) {
  const auto path = std::filesystem::temp_directory_path() / "lensvp_mesh_bad.txt";
  auto expect_error = [&](const std::string& text, const std::string& needle) {
    std::ofstream(path) << text;
    try {
      read_mesh(path.string());
      ADD_FAILURE() << "accepted: " << text;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error("hello\n", ":1: not a mesh file");
  expect_error("lensvp-mesh 1\nwidth 64\nheight 64\nsquare 64\nnodes 3 2\n", ":5: nodes 3 2 do not match");
  expect_error("lensvp-mesh 1\nwidth 64\nheight 64\nsquare 64\nnodes 2 2\n0 0\n0 0\n0 x\n", ":8: expected 'DX DY'");
  expect_error("lensvp-mesh 1\nwidth 64\nheight 64\nsquare 64\nnodes 2 2\n0 0\n0 0\n", "ends after 2 of 4");
  expect_error("lensvp-mesh 1\nwidth 64\nheight 64\nsquare 64\nnodes 2 2\n40 0\n40 0\n40 0\n40 0\n", "D0");
  std::filesystem::remove(path);
  EXPECT_THROW(read_mesh("/nonexistent/mesh.txt"), std::invalid_argument);
}
