// Checksum behind (plain C++, no SystemC): a worker thread that takes whole frames, one after
// the other, and computes their fnv1a64 (checksum.h) while the simulation thread goes on with
// the next frame.  FNV-1a is one serial chain of multiplies (~0.4 ms a 720p frame whatever the
// loop); on the machine's other core it costs the simulation nothing.  The value is the one
// the display would have computed itself: same function, same bytes.
// The frame handed over must not be written until its checksum has been asked for (result()).
#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <opencv2/core.hpp>
#include <thread>
#include <vector>

namespace lensvp::models {

class ChecksumBehind {
 public:
  ChecksumBehind();
  ~ChecksumBehind();  // finishes the frames handed over, then joins the worker
  ChecksumBehind(const ChecksumBehind&) = delete;
  ChecksumBehind& operator=(const ChecksumBehind&) = delete;

  // Hands a continuous frame over; returns its ticket (0, 1, 2, ... in order).
  std::size_t add(const cv::Mat& frame);
  // The checksum of the frame of `ticket`; waits (wall-clock time only) until it is done.
  std::uint64_t result(std::size_t ticket);

 private:
  void run();

  std::mutex mutex_;
  std::condition_variable work_, finished_;
  std::deque<cv::Mat> queue_;          // handed over, not yet checksummed
  std::vector<std::uint64_t> sums_;    // by ticket, the ones done
  std::size_t added_ = 0;
  bool stop_ = false;
  std::thread worker_;
};

}  // namespace lensvp::models
