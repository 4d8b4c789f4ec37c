#include "common/checksum_behind.h"

#include <stdexcept>

#include "common/checksum.h"
#include "common/worker_thread.h"

namespace lensvp::models {

ChecksumBehind::ChecksumBehind() {
  worker_ = start_worker_thread("lensvp-checksum", [this] { run(); });
}

ChecksumBehind::~ChecksumBehind() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  work_.notify_all();
  worker_.join();
}

std::size_t ChecksumBehind::add(const cv::Mat& frame) {
  if (!frame.isContinuous()) throw std::invalid_argument("checksum behind: the frame must be continuous");
  std::size_t ticket;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.push_back(frame);
    ticket = added_++;
  }
  work_.notify_one();
  return ticket;
}

std::uint64_t ChecksumBehind::result(std::size_t ticket) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (ticket >= added_) throw std::out_of_range("checksum behind: no frame with that ticket");
  finished_.wait(lock, [&] { return ticket < sums_.size(); });
  return sums_[ticket];
}

void ChecksumBehind::run() {
  for (;;) {
    cv::Mat frame;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      work_.wait(lock, [this] { return stop_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopped, nothing left
      frame = queue_.front();      // stays queued (referenced) until its sum is in
    }
    const std::uint64_t sum = fnv1a64(frame.data, frame.total() * frame.elemSize());
    {
      std::lock_guard<std::mutex> lock(mutex_);
      queue_.pop_front();
      sums_.push_back(sum);
    }
    finished_.notify_all();
  }
}

}  // namespace lensvp::models
