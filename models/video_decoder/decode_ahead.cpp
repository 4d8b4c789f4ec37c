#include "video_decoder/decode_ahead.h"

#include <chrono>
#include <stdexcept>

#include "common/worker_thread.h"

namespace lensvp::models {

DecodeAhead::DecodeAhead(std::function<DecodedFrame()> decode, int depth)
    : decode_(std::move(decode)), depth_(std::size_t(depth)) {
  if (depth < 1) throw std::invalid_argument("decode ahead: the queue must hold at least one frame");
  worker_ = start_worker_thread("lensvp-decode", [this] { run(); });
}

DecodeAhead::~DecodeAhead() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  space_.notify_all();
  worker_.join();
}

DecodedFrame DecodeAhead::take() {
  std::unique_lock<std::mutex> lock(mutex_);
  if (queue_.empty()) {
    const auto t0 = std::chrono::steady_clock::now();
    ready_.wait(lock, [this] { return !queue_.empty(); });
    ++waits_;
    waited_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  DecodedFrame f = std::move(queue_.front());
  queue_.pop_front();
  lock.unlock();
  space_.notify_one();
  return f;
}

void DecodeAhead::run() {
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      space_.wait(lock, [this] { return stop_ || queue_.size() < depth_; });
      if (stop_) return;
    }
    DecodedFrame f;
    try {
      f = decode_();
    } catch (...) {
      f.failure = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      queue_.push_back(std::move(f));
    }
    ready_.notify_one();
  }
}

}  // namespace lensvp::models
