// Decode ahead (plain C++, no SystemC): a worker thread that calls `decode` again and again and
// keeps up to `depth` of its results in a bounded queue; take() hands them over strictly in the
// order they were made.  The k-th take() returns the k-th decode() whatever the two threads'
// timing, so a run is the same as one that decodes in the taking thread (only sooner).
//
// What it is for: a video file as the camera's input.  Decoding a frame and fitting it to the
// raster cost the simulation thread as much as simulating the board did; the worker does it on
// the machine's other core while the model simulates the frames before.  The model itself stays
// single-threaded SystemC: the worker never calls into SystemC, and what goes wrong while it
// decodes travels with the frame (DecodedFrame) to be reported in the simulation thread.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <opencv2/core.hpp>
#include <string>
#include <thread>

namespace lensvp::models {

// One input frame as the decoder made it: the picture fitted to the raster, or why not.
struct DecodedFrame {
  cv::Mat picture;
  std::string stopped;         // the clip stopped decoding: reported by the taker (SC_REPORT_ERROR)
  std::exception_ptr failure;  // what decode() threw, rethrown by the taker
};

class DecodeAhead {
 public:
  // `decode` runs only on the worker; depth >= 1 results are held at most (the memory bound).
  DecodeAhead(std::function<DecodedFrame()> decode, int depth);
  ~DecodeAhead();  // stops the worker (after the decode it is in, if any) and joins it
  DecodeAhead(const DecodeAhead&) = delete;
  DecodeAhead& operator=(const DecodeAhead&) = delete;

  // The next result in order; waits (wall-clock time only) while the worker has none ready.
  DecodedFrame take();
  int depth() const { return int(depth_); }
  // take() calls that found nothing ready and waited for the worker, and their wall time (the
  // worker fell behind: a figure of this run's speed, not of the model).
  int waits() const { return waits_; }
  double waited_s() const { return waited_s_; }

 private:
  void run();

  std::function<DecodedFrame()> decode_;
  std::size_t depth_;
  std::mutex mutex_;
  std::condition_variable ready_, space_;
  std::deque<DecodedFrame> queue_;
  bool stop_ = false;
  int waits_ = 0;         // (the taker's own: read and written in its thread only)
  double waited_s_ = 0;
  std::thread worker_;
};

}  // namespace lensvp::models
