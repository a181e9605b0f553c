#include "engine/parallel.hpp"

#include <sched.h>

#include <stdexcept>
#include <algorithm>
#include <string>
#include <system_error>

namespace dronesim {

namespace {
constexpr std::size_t kBlocksPerThread = 8;
}  // namespace

unsigned available_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0) return static_cast<unsigned>(std::max(1, CPU_COUNT(&set)));
  return std::max(1u, std::thread::hardware_concurrency());
}

ParallelFor::ParallelFor(unsigned threads) {
  try {
    for (unsigned i = 1; i < threads; ++i) workers_.emplace_back([this] { worker(); });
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
    block_ = std::max<std::size_t>(1, n / (kBlocksPerThread * parts));
    next_.store(0, std::memory_order_relaxed);
    pending_ = static_cast<unsigned>(workers_.size());
    ++generation_;
  }
  start_.notify_all();
  take_blocks(body);
  // The workers' writes are seen here through the mutex they release when done.
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [this] { return pending_ == 0; });
}

void ParallelFor::take_blocks(const std::function<void(std::size_t, std::size_t)>& body) {
  for (;;) {
    const std::size_t begin = next_.fetch_add(1, std::memory_order_relaxed) * block_;
    if (begin >= n_) return;
    body(begin, std::min(n_, begin + block_));
  }
}

void ParallelFor::worker() {
  unsigned long seen = 0;
  for (;;) {
    const std::function<void(std::size_t, std::size_t)>* body = nullptr;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      body = body_;
    }
    take_blocks(*body);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (--pending_ == 0) done_.notify_one();
    }
  }
}

}  // namespace dronesim
