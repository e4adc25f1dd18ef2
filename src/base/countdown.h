#pragma once
// Work items done out of a known total, for a thread that reports progress while others work:
// it wakes every `period` to report, and at once when the work is over.
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>

namespace halfcar {

class Countdown {
 public:
  explicit Countdown(int total) : total_(total) {}

  void Add(int n) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_ += n;
    }
    changed_.notify_all();
  }
  // No more will come (a failure ends the work early).
  void Stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopped_ = true;
    }
    changed_.notify_all();
  }
  int done() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return done_;
  }
  // Calls report(done) every `period` until all are done or Stop; returns as soon as either
  // happens, not at the end of a period.
  void Wait(std::chrono::milliseconds period, const std::function<void(int)>& report) {
    std::unique_lock<std::mutex> lock(mutex_);
    const auto over = [&] { return done_ >= total_ || stopped_; };
    while (!changed_.wait_for(lock, period, over)) {
      const int done = done_;
      lock.unlock();
      report(done);
      lock.lock();
    }
  }

 private:
  const int total_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  int done_ = 0;
  bool stopped_ = false;
};

}  // namespace halfcar
