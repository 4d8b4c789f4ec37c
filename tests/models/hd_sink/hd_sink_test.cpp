// Hd720Timing (SMPTE 296M from 74.25 MHz) and the HdSink: scanlines with their ready times,
// underruns against the display time of every pixel (counted, magenta, reported), rows that
// never came, checksums, PNG output.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "common/checksum.h"
#include "common/late_pixels.h"
#include "common/scanline.h"
#include "hd_sink/hd_sink.h"
#include "support/test_initiator.h"

namespace lensvp::models {
namespace {

using sc_core::sc_time;

TEST(Hd720Timing, SixtyAndFiftyHertzRasters) {
  const Hd720Timing t60 = hd720_timing(60), t50 = hd720_timing(50);
  EXPECT_EQ(t60.h_total(), 1650);
  EXPECT_EQ(t50.h_total(), 1980);
  EXPECT_EQ(t60.v_total(), 750);
  EXPECT_EQ(t50.v_total(), 750);
  EXPECT_DOUBLE_EQ(t60.frame_rate(), 60.0);
  EXPECT_DOUBLE_EQ(t50.frame_rate(), 50.0);
  EXPECT_NEAR(t60.active_pixel_rate() / 1e6, 55.296, 1e-9);
  EXPECT_NEAR(t50.active_pixel_rate() / 1e6, 46.08, 1e-9);
  // Sample (x, y) of frame f at f·T_frame + (25 + y)·T_line + (h_blank + x)·T_sample.
  const Clock& px = t60.pixel_clock;
  EXPECT_EQ(t60.pixel_time(0, 0, 0), px.cycles(25 * 1650) + px.cycles(370));
  EXPECT_NEAR((t50.pixel_time(1, 10, 5) - t50.frame_start(1)).to_seconds(),
              ((25 + 10) * 1980 + 700 + 5) / 74.25e6, 1e-12);
  // The last active sample ends five lines (the front porch) before the next vsync.
  EXPECT_NEAR((t60.frame_start(1) - t60.pixel_time(0, 719, 1279)).to_seconds(), (5 * 1650 + 1) / 74.25e6, 1e-12);
  EXPECT_THROW(hd720_timing(30), std::invalid_argument);
}

TEST(LatePixels, TheRunOfLatePixelsIsWhatAPixelByPixelCheckFinds) {
  const sc_time px(13468, sc_core::SC_PS);
  // Pixel 0 ready from 5 us early to 30 us late, pixels faster, as fast and slower than shown.
  for (int ready_ns : {0, 4900, 5000, 5001, 5013, 5500, 9000, 14000, 35000})
    for (int interval_ps : {0, 6000, 13467, 13468, 13469, 19048, 40000}) {
      const sc_time shown(10, sc_core::SC_US), ready = shown - sc_time(5, sc_core::SC_US) + sc_time(ready_ns, sc_core::SC_NS);
      const LatePixels l = late_pixels(ready, double(interval_ps), shown, px.to_seconds() * 1e12, 1280);
      std::uint64_t n = 0;
      int first = -1;
      for (int x = 0; x < 1280; ++x) {
        const double slack = (shown.to_seconds() + x * px.to_seconds() -
                              ready.to_seconds() - x * interval_ps * 1e-12) * 1e12;
        if (slack < -LatePixels::kTolerancePs) n += 1, first = first < 0 ? x : first;
      }
      EXPECT_EQ(l.count, n) << ready_ns << " ns, " << interval_ps << " ps";
      EXPECT_EQ(l.first, first) << ready_ns << " ns, " << interval_ps << " ps";
    }
}

struct Bench {
  Hd720Timing timing = hd720_timing(60);
  HdSink sink{"sink", timing};
  test::TestInitiator init{"init"};
  Bench() { init.socket.bind(sink.in); }
};

// Sends row y of frame 0 filled with `value`, pixel 0 ready at `first_ready`, then `interval`.
tlm::tlm_response_status send(test::TestInitiator& init, int y, std::uint8_t value, sc_time first_ready,
                              sc_time interval) {
  std::vector<std::uint8_t> line(1280 * 3, value);
  ScanlineExt ext;
  ext.frame = 0;
  ext.row = y;
  ext.first_ready = first_ready;
  ext.pixel_interval_ps = interval.to_seconds() * 1e12;
  ext.source_frame = 4;
  tlm::tlm_generic_payload gp;
  gp.set_command(tlm::TLM_WRITE_COMMAND);
  gp.set_data_ptr(line.data());
  gp.set_data_length(unsigned(line.size()));
  gp.set_streaming_width(unsigned(line.size()));
  gp.set_extension(&ext);
  sc_time d;
  init.socket->b_transport(gp, d);
  gp.clear_extension(&ext);
  return gp.get_response_status();
}

TEST(HdSink, PixelsReadyInTimeAreNoUnderrunSlowerOnesRunLate) {
  Bench b;
  int warnings = 0;
  sc_core::sc_report_handler::set_actions("lensvp/hd_sink", sc_core::SC_WARNING, sc_core::SC_DO_NOTHING);
  b.init.body = [&](test::TestInitiator& init) {
    const Hd720Timing& t = b.timing;
    const sc_time px = t.pixel_clock.period();
    // Row 0: ready exactly when shown, one pixel a sample clock: on time.
    EXPECT_EQ(send(init, 0, 10, t.pixel_time(0, 0, 0), px), tlm::TLM_OK_RESPONSE);
    EXPECT_EQ(b.sink.underruns(), 0u);
    // Row 1: from the h-blank start, one pixel per 2 clocks of 105 MHz (19.05 ns vs 13.47 ns): pixel x is
    // late when 14 clocks + x·19.048 ns > 370 samples + x·13.468 ns (from x = 870 on).
    const Clock unit{"unit", 105.0};
    EXPECT_EQ(send(init, 1, 20, t.line_start(0, 1) + unit.cycles(14), unit.cycles(2)), tlm::TLM_OK_RESPONSE);
    const double lead_ns = 370 / 74.25e-3 - 14 / 105e-3, step_ns = 2 / 105e-3 - 1 / 74.25e-3;
    const int first_late = int(std::ceil(lead_ns / step_ns));
    EXPECT_EQ(b.sink.underruns(), std::uint64_t(1280 - first_late));
    warnings = int(sc_core::sc_report_handler::get_count("lensvp/hd_sink"));
    b.sink.end_frame(0);
  };
  sc_core::sc_start();
  EXPECT_EQ(warnings, 1);
  const cv::Mat& img = b.sink.last_image();
  EXPECT_EQ(img.at<cv::Vec3b>(1, 0), cv::Vec3b(20, 20, 20));
  EXPECT_EQ(img.at<cv::Vec3b>(1, 1279), cv::Vec3b(255, 0, 255)) << "late pixels are magenta";
  // Rows 2..719 never came: whole rows of underruns, magenta.
  const auto& f = b.sink.frames().at(0);
  EXPECT_EQ(f.underruns, b.sink.underruns());
  EXPECT_GT(f.underruns, 718u * 1280u);
  EXPECT_EQ(img.at<cv::Vec3b>(700, 5), cv::Vec3b(255, 0, 255));
  EXPECT_EQ(f.checksum, fnv1a64(img.data, img.total() * img.elemSize()));
  EXPECT_EQ(f.source_frame, 4);
}

// The checksum behind (a worker, a second buffer) gives each frame the checksum the display
// computes itself, whatever rows came, and the last image is the last frame ended.
TEST(DisplayFrames, ChecksumBehindGivesTheSameChecksumsAndLastImage) {
  sc_core::sc_report_handler::set_actions("lensvp/test_display", sc_core::SC_WARNING, sc_core::SC_DO_NOTHING);
  const int w = 64, h = 24;
  DisplayFrames now(w, h, 3, "lensvp/test_display"), behind(w, h, 3, "lensvp/test_display");
  behind.set_checksum_behind(true);
  std::vector<std::uint64_t> expected;
  for (int f = 0; f < 5; ++f) {
    for (int y = 0; y < h; ++y) {
      if (f == 2 && y % 3 == 1) continue;  // rows that never came: magenta
      std::vector<std::uint8_t> line(std::size_t(w) * 3);
      for (std::size_t i = 0; i < line.size(); ++i) line[i] = std::uint8_t(f * 31 + y * 7 + int(i));
      ScanlineExt ext;
      ext.frame = f;
      ext.row = y;
      ext.source_frame = f;
      LatePixels late;
      if (f == 3 && y == 5) late.count = 10, late.first = w - 10, late.slack0 = 1e6, late.step = -1e6 / (w - 10.5);
      now.show_row(ext, line.data(), late);
      behind.show_row(ext, line.data(), late);
    }
    const DisplayedFrame& a = now.end_frame(f);
    expected.push_back(a.checksum);
    EXPECT_EQ(a.checksum, fnv1a64(now.last_image().data, now.last_image().total() * 3));
    behind.end_frame(f, false);
    EXPECT_EQ(cv::norm(now.last_image(), behind.last_image(), cv::NORM_INF), 0.0) << "frame " << f;
  }
  ASSERT_EQ(behind.frames().size(), expected.size());
  for (std::size_t f = 0; f < expected.size(); ++f) {
    EXPECT_EQ(behind.frames()[f].checksum, expected[f]) << "frame " << f;
    EXPECT_EQ(behind.frames()[f].underruns, now.frames()[f].underruns) << "frame " << f;
  }
  EXPECT_NE(expected[2], expected[1]);
  EXPECT_GT(now.frames()[3].underruns, 0u);
}

TEST(HdSink, RefusesALineThatIsNotOneRowOfPixels) {
  Bench b;
  b.init.body = [&](test::TestInitiator& init) {
    std::vector<std::uint8_t> line(640 * 3, 0);
    sc_time d;
    EXPECT_EQ(init.transport(tlm::TLM_WRITE_COMMAND, 0, line.data(), unsigned(line.size()), d),
              tlm::TLM_GENERIC_ERROR_RESPONSE);
  };
  sc_core::sc_start();
}

TEST(HdSink, WritesEachFrameAsPng) {
  Bench b;
  const std::string dir = std::filesystem::temp_directory_path() / ("hd_sink_test_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  b.sink.set_output_dir(dir);
  b.init.body = [&](test::TestInitiator& init) {
    for (int y = 0; y < 720; ++y)
      send(init, y, std::uint8_t(y / 3), b.timing.pixel_time(0, y, 0), b.timing.pixel_clock.period());
    b.sink.end_frame(0);
  };
  sc_core::sc_start();
  EXPECT_EQ(b.sink.underruns(), 0u);
  const cv::Mat png = cv::imread(dir + "/frame_00000.png", cv::IMREAD_COLOR);
  ASSERT_FALSE(png.empty());
  EXPECT_EQ(cv::norm(png, b.sink.last_image(), cv::NORM_INF), 0.0);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace lensvp::models
