// SharedOnce: a per-scene structure built on first need by whichever query needs it first, under that
// query's termination, and then shared read-only by every query (environment.hpp).
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>

#include "tightfit/termination.hpp"

namespace tightfit::detail {

template <class T>
class SharedOnce {
 public:
  /// The value, building it with `build(termination)` (which returns null when the termination
  /// stopped it: nothing is kept, and a later call builds afresh) if no thread has yet.  A thread that
  /// finds another building waits, polling its own termination every 5 ms, and returns null once it
  /// expires.  Thread-safe; O(1) once built.
  template <class Build>
  const T* get(const Termination& termination, Build&& build) {
    if (const T* v = ready_.load(std::memory_order_acquire)) return v;
    std::unique_lock lock(mutex_);
    while (building_ && ready_.load(std::memory_order_acquire) == nullptr) {
      if (termination.expired()) return nullptr;
      done_.wait_for(lock, std::chrono::milliseconds(5));
    }
    if (const T* v = ready_.load(std::memory_order_acquire)) return v;
    building_ = true;
    lock.unlock();
    std::unique_ptr<const T> made;
    try {
      made = build(termination);
    } catch (...) {
      finish(nullptr);
      throw;
    }
    return finish(std::move(made));
  }

 private:
  const T* finish(std::unique_ptr<const T> made) {
    const T* v = nullptr;
    {
      std::lock_guard guard(mutex_);
      if (made) {
        value_ = std::move(made);
        v = value_.get();
        ready_.store(v, std::memory_order_release);
      }
      building_ = false;
    }
    done_.notify_all();
    return v;
  }

  std::mutex mutex_;
  std::condition_variable done_;
  bool building_ = false;               ///< guarded by mutex_
  std::unique_ptr<const T> value_;      ///< set once, under mutex_
  std::atomic<const T*> ready_{nullptr};
};

}  // namespace tightfit::detail
