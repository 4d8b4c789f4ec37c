// The firmware's integer arithmetic against the core (no platform): the LUT generator and
// the register parameters.
#include <gtest/gtest.h>

#include "core/magnification.h"
#include "core/mapping.h"
#include "lensvp_fw.h"

using namespace lensvp;

TEST(FirmwareLut, AllEntriesBitIdenticalToTheCore) {
  const core::MagnificationLut lut;
  uint16_t fw[256];
  lensvp_lut_build(fw);
  for (int i = 0; i < core::MagnificationLut::kEntries; ++i)
    EXPECT_EQ(fw[i], lut.stored(i)) << "entry " << i;
  EXPECT_EQ(fw[0], 0xFFFF) << "M(0) = 1 exactly";
}

namespace {
void expect_params_equal(core::Normalisation norm, unsigned fw_norm) {
  core::CorrectionConfig c;
  c.width = 640;
  c.height = 480;
  c.norm = norm;
  c.k = 0.3;
  const core::PipelineParams p = core::make_pipeline_params(c);
  lensvp_params fp;
  lensvp_params_init(&fp, 640, 480, fw_norm);
  EXPECT_EQ(fp.cx2, std::uint32_t(p.cx2));
  EXPECT_EQ(fp.cy2, std::uint32_t(p.cy2));
  EXPECT_EQ(fp.norm, p.norm);
  EXPECT_EQ(fp.norm_shift, std::uint32_t(p.norm_shift));
  // The range check: the firmware's worst k*r_u^2 equals the core's for every k it may
  // step through, and it refuses exactly the k the core refuses.
  for (std::uint32_t k = 0; k < 2 * 65536; k += 97) {
    core::PipelineParams q = p;
    q.k_q16 = k;
    ASSERT_EQ(lensvp_params_max_kr2(&fp, k), q.max_kr2_q16()) << "k_q16 " << k;
    EXPECT_EQ(lensvp_params_k_ok(&fp, k) != 0, q.max_kr2_q16() < core::kKR2One) << "k_q16 " << k;
  }
}
}  // namespace

TEST(FirmwareParams, CornerNormalisationEqualsTheCoreFor640x480) {
  expect_params_equal(core::Normalisation::corner, LENSVP_FW_NORM_CORNER);
}

TEST(FirmwareParams, EdgeNormalisationEqualsTheCoreFor640x480) {
  expect_params_equal(core::Normalisation::edge, LENSVP_FW_NORM_EDGE);
}

TEST(FirmwareParams, OtherSizesEqualTheCore) {
  for (auto [w, h] : {std::pair{720, 576}, {320, 240}, {1280, 720}, {2, 2}, {8192, 8192}}) {
    core::CorrectionConfig c;
    c.width = w;
    c.height = h;
    c.k = 0;
    const core::PipelineParams p = core::make_pipeline_params(c);
    lensvp_params fp;
    lensvp_params_init(&fp, std::uint32_t(w), std::uint32_t(h), LENSVP_FW_NORM_CORNER);
    EXPECT_EQ(fp.norm, p.norm) << w << "x" << h;
    EXPECT_EQ(fp.norm_shift, std::uint32_t(p.norm_shift)) << w << "x" << h;
    EXPECT_EQ(fp.cx2, std::uint32_t(p.cx2));
    EXPECT_EQ(fp.cy2, std::uint32_t(p.cy2));
  }
}
