#include "engine/parallel.hpp"

#include <stdexcept>
#include <string>
#include <system_error>

namespace dronesim {

ParallelFor::ParallelFor(unsigned threads) {
  try {
    for (unsigned i = 1; i < threads; ++i) workers_.emplace_back([this, i] { worker(i); });
  } catch (const std::system_error& e) {
    // Stop and join the workers already started before giving up: a half-built pool must not
    // be left waiting (it used to deadlock while unwinding).
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    start_.notify_all();
    for (auto& t : workers_) t.join();
    throw std::runtime_error("cannot start " + std::to_string(threads) + " threads (DRONESIM_THREADS): " + e.what());
  }
}

ParallelFor::~ParallelFor() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  start_.notify_all();
  for (auto& t : workers_) t.join();
}

void ParallelFor::run(std::size_t n, const std::function<void(std::size_t, std::size_t)>& body) {
  const std::size_t parts = threads();
  if (parts == 1 || n < 2 * parts) {
    body(0, n);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    body_ = &body;
    n_ = n;
    pending_ = static_cast<unsigned>(workers_.size());
    ++generation_;
  }
  start_.notify_all();
  body(0, n / parts);  // chunk 0 on the caller: [n * 0 / parts, n * 1 / parts)
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [this] { return pending_ == 0; });
}

void ParallelFor::worker(unsigned index) {
  unsigned long seen = 0;
  for (;;) {
    std::size_t begin = 0, end = 0;
    const std::function<void(std::size_t, std::size_t)>* body = nullptr;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      const std::size_t parts = threads();
      begin = n_ * index / parts;
      end = n_ * (index + 1) / parts;
      body = body_;
    }
    (*body)(begin, end);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (--pending_ == 0) done_.notify_one();
    }
  }
}

}  // namespace dronesim
