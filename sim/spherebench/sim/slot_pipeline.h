// A two-stage pipeline over a fixed pool of reusable job slots: the calling thread fills a slot
// (acquire, then submit) and one worker thread processes the submitted slots strictly in
// submission order, so whatever the worker writes comes out exactly as a serial run would write it.
// At most `slots` jobs are in flight; acquire() blocks until the worker has released one. The
// first exception the worker throws is kept: later jobs are skipped (their slots released), and
// finish() — which waits for the worker — rethrows it. The worker may lower its own scheduling
// priority at start (`on_start`). Nothing here allocates per job.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace sb::sim {

template <typename Job>
class SlotPipeline {
 public:
  using Process = std::function<void(Job&)>;

  SlotPipeline(std::size_t slots, Process process, std::function<void()> on_start = {})
      : slots_(slots), process_(std::move(process)) {
    for (std::size_t i = 0; i < slots; ++i) free_.push_back(i);
    worker_ = std::thread([this, on_start = std::move(on_start)] {
      if (on_start) on_start();
      run();
    });
  }
  SlotPipeline(const SlotPipeline&) = delete;
  SlotPipeline& operator=(const SlotPipeline&) = delete;
  ~SlotPipeline() { stop(); }

  // A free slot to fill (blocks while all are in flight); its index goes back through submit().
  std::size_t acquire() {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_free_.wait(lock, [&] { return !free_.empty(); });
    const std::size_t slot = free_.front();
    free_.pop_front();
    return slot;
  }
  Job& job(std::size_t slot) { return slots_[slot]; }
  // Hands a filled slot to the worker; jobs are processed in the order they are submitted.
  void submit(std::size_t slot) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ready_.push_back(slot);
    }
    cv_ready_.notify_one();
  }
  // Waits until every submitted job is processed and the worker has stopped; rethrows the first
  // exception the worker met.
  void finish() {
    stop();
    if (error_) std::rethrow_exception(error_);
  }

 private:
  void run() {
    for (;;) {
      std::size_t slot;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        cv_ready_.wait(lock, [&] { return !ready_.empty() || closing_; });
        if (ready_.empty()) return;
        slot = ready_.front();
        ready_.pop_front();
      }
      if (!error_) {
        try {
          process_(slots_[slot]);
        } catch (...) {
          error_ = std::current_exception();
        }
      }
      {
        std::lock_guard<std::mutex> lock(mutex_);
        free_.push_back(slot);
      }
      cv_free_.notify_one();
    }
  }
  void stop() {
    if (!worker_.joinable()) return;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      closing_ = true;
    }
    cv_ready_.notify_one();
    worker_.join();
  }

  std::vector<Job> slots_;
  Process process_;
  std::deque<std::size_t> free_, ready_;
  std::mutex mutex_;
  std::condition_variable cv_free_, cv_ready_;
  bool closing_ = false;
  std::exception_ptr error_;  // written by the worker only, read after it has stopped
  std::thread worker_;        // last: started once everything above exists
};

}  // namespace sb::sim
