#pragma once
// Runs many partitions in parallel. Partitions share nothing while they advance, so the result
// is bit-identical for any number of threads.
#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

#include "neuroshard/core/partition.hpp"

namespace neuroshard {

// Calls task(i) for i in [0, n) on `threads` workers (0: all hardware threads). Tasks are taken
// in index order. If tasks throw, every task before the first that threw (by index) still runs,
// and that task's exception is rethrown after all workers stop: the error one thread would give.
void parallel_for(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& task);

unsigned resolve_threads(unsigned requested);

class Simulator {
 public:
  explicit Simulator(unsigned threads = 0) : threads_(resolve_threads(threads)) {}

  Partition& add_partition(const PartitionConfig& config) {
    partitions_.push_back(std::make_unique<Partition>(config));
    return *partitions_.back();
  }
  std::size_t size() const { return partitions_.size(); }
  Partition& partition(std::size_t i) { return *partitions_.at(i); }
  unsigned threads() const { return threads_; }

  void run(double duration_ms) {
    parallel_for(partitions_.size(), threads_, [&](std::size_t i) { partitions_[i]->run(duration_ms); });
  }

 private:
  unsigned threads_;
  std::vector<std::unique_ptr<Partition>> partitions_;
};

}  // namespace neuroshard
