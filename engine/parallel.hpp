// A fixed pool of worker threads that runs one loop body over an index range, split into equal
// contiguous chunks (chunk k always on the same thread). Each index must touch only its own
// data; then the result is the same as a serial loop, bit for bit, whatever the thread count.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace dronesim {

class ParallelFor {
 public:
  /// threads = total threads including the caller (1: everything runs on the caller).
  explicit ParallelFor(unsigned threads);
  ~ParallelFor();
  ParallelFor(const ParallelFor&) = delete;
  ParallelFor& operator=(const ParallelFor&) = delete;

  /// body(begin, end) for contiguous chunks covering [0, n); returns when all are done.
  void run(std::size_t n, const std::function<void(std::size_t, std::size_t)>& body);
  unsigned threads() const { return static_cast<unsigned>(workers_.size()) + 1; }

 private:
  void worker(unsigned index);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  const std::function<void(std::size_t, std::size_t)>* body_ = nullptr;
  std::size_t n_ = 0;
  unsigned long generation_ = 0;  ///< bumped for every run()
  unsigned pending_ = 0;          ///< workers still busy with this generation
  bool stop_ = false;
};

}  // namespace dronesim
