#pragma once
// Random streams keyed by (seed, key...): a partition's stream depends on what the partition is
// (for example the expert index), never on the thread or process that runs it.
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <random>
#include <vector>

namespace neuroshard {

class RandomStream {
 public:
  RandomStream(std::uint64_t seed, std::initializer_list<std::uint64_t> key) {
    std::vector<std::uint32_t> words{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)};
    for (std::uint64_t k : key) {
      words.push_back(static_cast<std::uint32_t>(k));
      words.push_back(static_cast<std::uint32_t>(k >> 32));
    }
    std::seed_seq sequence(words.begin(), words.end());
    engine_.seed(sequence);
  }

  std::uint64_t next_u64() { return engine_(); }
  // Uniform in [0, 1) with 53 random bits; written out so that it is the same on every platform.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Uniform in (0, 1], safe to take the logarithm of.
  double uniform_open_zero() { return 1.0 - uniform(); }
  // Steps until the next event of a per-step Bernoulli(p) process, counting from the current step:
  // P(k) = (1 - p)^k p. Exactly the distribution of drawing rand() < p on every step.
  std::int64_t geometric(double p) {
    if (p >= 1.0) return 0;
    return geometric_with_log_keep(std::log1p(-p));
  }
  // The same draw for 0 < p < 1 given log1p(-p), for callers that draw many times with one p.
  std::int64_t geometric_with_log_keep(double log_keep) {
    const double k = std::floor(std::log(uniform_open_zero()) / log_keep);
    return k > 9.0e18 ? INT64_MAX / 4 : static_cast<std::int64_t>(k);
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace neuroshard
