// Image and video files (OpenCV's imgcodecs and videoio), loaded on first use.
//
// Those two OpenCV modules pull in about 220 shared libraries (codecs, FFmpeg, GStreamer, GDAL)
// whose loading and relocation cost ~0.2 s at every start of the process; a run on the built-in
// test pattern never reads or writes a file.  So the calls live in a small plugin of our own,
// liblensvp_media.so, that links them and is dlopen()ed the first time a file is read or written.
// Where the plugin is looked for: $LENSVP_MEDIA_PLUGIN, then beside the running executable, then
// where the build put it.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <string>

namespace lensvp::media {

// cv::imread / cv::imwrite (cv::IMREAD_* flags); throw std::runtime_error when the plugin cannot be loaded.
// imwrite encodes in memory (cv::imencode) and writes with fileio::write_file: false for an
// extension OpenCV cannot write, std::runtime_error when a write fails (nothing is left then).
// The codecs' messages on stderr are held back (the caller says what went wrong in one line);
// a JPEG the decoder finds truncated or corrupt is refused (std::invalid_argument).
cv::Mat imread(const std::string& path, int flags);
// Why `path` cannot be an image or video file at all ("no such file", "is a directory", "is
// empty", "is not a regular file"), or "" — checked before any decoder sees it.
std::string input_file_problem(const std::string& path);
bool imwrite(const std::string& path, const cv::Mat& image);

// A video file (cv::VideoCapture).  open_video's reader runs each read with stderr caught
// (the codecs' messages discarded) until leave_stderr_alone(): from then on reads do not touch
// the process's stderr, so that a worker thread may read while the simulation thread writes to
// it (FFmpeg's own log is off in this process: OPENCV_FFMPEG_LOGLEVEL, unless the user set it).
class VideoReader {
 public:
  virtual ~VideoReader() = default;
  virtual bool is_opened() const = 0;
  virtual bool read(cv::Mat& frame) = 0;  // the next frame; false at the end
  virtual void rewind() = 0;              // back to frame 0
  virtual void leave_stderr_alone() {}
};
std::unique_ptr<VideoReader> open_video(const std::string& path);

// True once the plugin has been loaded in this process (tests: a pattern run must not load it).
bool plugin_loaded();

}  // namespace lensvp::media
