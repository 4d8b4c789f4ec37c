// The sparse rectangular displacement mesh of Přibyl & Zemčík (2010), §3 and Table 1.
//
// The output raster is covered by squares of `square` px; every node (corner) holds the
// displacement d = distorted input position - output position, in pixels, per direction.
// Inside a rectangle the displacement is the bilinear interpolation of its four nodes, held
// as four coefficients per direction and evaluated by Algorithm 1 with one addition a pixel.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "core/mapping.h"

namespace lensvp::resampler {

// The hd720 platform's default lens: the one-parameter barrel model (2003 paper, corner
// normalisation, centred) with this k on 1280x720.  Its mesh's largest vertical displacement is
// 9.97 px (horizontal 17.65 px): the mesh needs 27 lines, inside the paper's 31 (+-12 px).
constexpr double kDefaultBarrelK = 0.03;
constexpr int kDefaultWidth = 1280;
constexpr int kDefaultHeight = 720;
constexpr int kDefaultSquare = 64;
// That lens as a configuration of the barrel model.
core::CorrectionConfig default_lens();

enum class Axis { x, y };

// Table 1 formats, as integers in units of their LSB.
struct RectCoeffs {          // one rectangle, one direction
  std::int32_t d0;           // D0: displacement of the top-left pixel, s5.4 (10 bits: sign at 2^5, LSB 2^-4)
  std::int32_t dc0;          // DC0: change per pixel along the first row, 9 bits: sign at 2^-2, LSB 2^-10
  std::int32_t dr;           // DR: change per row of the first pixel's displacement, as DC0
  std::int32_t ddc;          // DDC: change of DC per row (DC_{n+1} - DC_n), 13 bits: sign at 2^-4, LSB 2^-16
};
constexpr int kD0Bits = 10, kD0FracBits = 4;
constexpr int kDC0Bits = 9, kDC0FracBits = 10;   // DC0 and DR
constexpr int kDDCBits = 13, kDDCFracBits = 16;
// The running displacement D and the accumulators DoR and DC: s5.16 (22 bits, LSB 2^-16 px, |D| < 32).
constexpr int kDispBits = 22, kDispFracBits = 16;
// Mesh memory: bits per rectangle and direction (D0 + DC0 + DR + DDC).
constexpr int kCoeffBitsPerDirection = kD0Bits + 2 * kDC0Bits + kDDCBits;  // 41

struct DisplacementMesh {
  int width = 0, height = 0;   // output raster
  int square = 64;             // mesh square size, px
  int cols = 0, rows = 0;      // rectangles: ceil(width/square) x ceil(height/square)
  std::vector<double> node_dx, node_dy;        // (cols+1)*(rows+1) node displacements, px: input = output + d
  std::vector<RectCoeffs> coeff_x, coeff_y;    // cols*rows, row-major

  // Node (i, j) sits at output pixel (i*square, j*square); the last row/column of nodes may lie
  // beyond the raster (the model is evaluated there too).
  std::size_t node(int i, int j) const { return std::size_t(j) * std::size_t(cols + 1) + std::size_t(i); }
  const std::vector<RectCoeffs>& coeffs(Axis a) const { return a == Axis::x ? coeff_x : coeff_y; }
  long long memory_bits() const { return 2LL * cols * rows * kCoeffBitsPerDirection; }
};

// Builds the coefficients from node displacements (px) and validates them against Table 1:
// throws std::invalid_argument naming the rectangle, the coefficient and its allowed range
// when a value does not fit (|displacement| >= 32 px, |DC0|, |DR| >= 0.25, |DDC| >= 1/16, or a
// running displacement leaving s5.16 anywhere in the rectangle).
DisplacementMesh mesh_from_nodes(int width, int height, int square, std::vector<double> node_dx,
                                 std::vector<double> node_dy);

// The 2003 one-parameter barrel model with the exact M (same centre rounding and normalisation
// as core::float_mapping).
DisplacementMesh mesh_from_barrel(const core::CorrectionConfig& cfg, int square = 64);
// OpenCV's camera model: the map cv::initUndistortRectifyMap(K, dist, I, K, ...) gives.
DisplacementMesh mesh_from_camera(const cv::Mat& camera_matrix, const cv::Mat& dist_coeffs, cv::Size size,
                                  int square = 64);
// A mesh file larger than this is refused (a 4096x4096 raster at square 2: ~200 MB), and so
// is a line longer than 4096 characters.
constexpr std::size_t kMaxMeshFileBytes = std::size_t(256) << 20;
DisplacementMesh read_mesh(const std::string& path);   // text file, format in README.md
void write_mesh(const std::string& path, const DisplacementMesh& m);  // whole or not at all (fileio)
std::string mesh_file_text(const DisplacementMesh& m);                // what write_mesh writes

// Algorithm 1 for one output row: d[x] for x in [0, width), s5.16, one addition per pixel
// (the row's DoR and DC are brought down the rectangle by additions too).
void displacement_row(const DisplacementMesh& m, Axis axis, int y, std::int32_t* d);

// The exact displacement of every output pixel (px), row-major, over a raster that may be
// larger than the image (mesh nodes beyond the last pixel).
struct ExactMap {
  int width = 0, height = 0;
  std::vector<double> dx, dy;
};
ExactMap exact_barrel_map(const core::CorrectionConfig& cfg, int width, int height);
ExactMap exact_camera_map(const cv::Mat& camera_matrix, const cv::Mat& dist_coeffs, cv::Size size);
// The nodes of an exact map (raster at least (cols*square+1) x (rows*square+1)).
DisplacementMesh mesh_from_map(const ExactMap& exact, int width, int height, int square);

// How well the mesh stands for the exact mapping over the output raster, px (Euclidean
// distance of the displacement vectors).  `worst`/`rms`: what the hardware computes (quantised
// coefficients, Algorithm 1); `worst_bilinear`: the bilinear of the unquantised nodes alone.
struct MeshError {
  double worst_px = 0, rms_px = 0, worst_bilinear_px = 0;
  int worst_x = 0, worst_y = 0;
  double max_abs_dx = 0, max_abs_dy = 0;   // of the mesh's displacement, px
};
MeshError mesh_error(const DisplacementMesh& m, const ExactMap& exact);
// Largest |dx| and |dy| the mesh produces over its raster (Algorithm 1 output), px.
std::pair<double, double> max_displacement(const DisplacementMesh& m);

}  // namespace lensvp::resampler
