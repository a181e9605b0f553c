// A fixed pool of worker threads that runs one loop body over an index range, in contiguous
// blocks (about 8 a thread) that the threads take in turn as they come free: a thread woken late,
// or a core the host lends elsewhere for a while, leaves its share to the others instead of
// holding everyone up. Each index must touch only its own data; then the result is the same as a
// serial loop, bit for bit, whatever the thread count and whichever thread takes a block.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace dronesim {

/// The cores this process may run on (its CPU affinity: what taskset, cgroups' cpusets and Slurm
/// allot), at least 1.
unsigned available_cores();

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
  void worker();
  /// Takes blocks of this run until none is left.
  void take_blocks(const std::function<void(std::size_t, std::size_t)>& body);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  const std::function<void(std::size_t, std::size_t)>* body_ = nullptr;
  std::size_t n_ = 0;
  std::size_t block_ = 1;                ///< indices per block in this run
  std::atomic<std::size_t> next_{0};     ///< the next block to take
  unsigned long generation_ = 0;  ///< bumped for every run()
  unsigned pending_ = 0;          ///< workers still busy with this generation
  bool stop_ = false;
};

}  // namespace dronesim
