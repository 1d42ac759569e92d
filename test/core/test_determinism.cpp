// Partitions share nothing while they advance: a simulation gives bit-identical spikes and
// weights for any number of threads, and each partition the same as if it ran alone.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "neuroshard/models/all.hpp"

namespace {

using namespace neuroshard;
using namespace neuroshard::models;

constexpr std::size_t kInputs = 40, kExcitatory = 8;

// A small expert: Poisson -> LifCondAdaptive (plastic, per-synapse delays) <-> LifCond.
// Weights, delays and rates are drawn from the partition's own stream, so they depend on its key.
struct SmallExpert {
  SpikeRasterMonitor* input_spikes;
  SpikeRasterMonitor* exc_spikes;
  SpikeRasterMonitor* inh_spikes;
  MatrixProjection<TraceStdp>* plastic;
  Population<LifCondAdaptive>* exc;
  std::vector<float> initial_weights;  // after normalisation, before any learning
};

SmallExpert build_expert(Partition& p) {
  auto& input = p.add_population<PoissonSource>("input", kInputs);
  auto& exc = p.add_population<LifCondAdaptive>("exc", kExcitatory);
  auto& inh = p.add_population<LifCond>("inh", kExcitatory);
  Eigen::MatrixXf weights(kInputs, kExcitatory), delays(kInputs, kExcitatory);
  for (Eigen::Index i = 0; i < weights.rows(); ++i)
    for (Eigen::Index j = 0; j < weights.cols(); ++j) {
      weights(i, j) = float(0.3 * (p.rng().uniform() + 0.01));
      delays(i, j) = float(10.0 * p.rng().uniform());
    }
  auto& plastic = p.connect(input, exc, "ge", Dense{weights, delays}, TraceStdp{});
  p.connect(exc, inh, "ge", OneToOne{10.4f});
  p.connect(inh, exc, "gi", AllToAllButSelf{17.0f});
  normalise_incoming(plastic.matrix(), 12.0);
  std::vector<float> rates(kInputs);
  for (float& r : rates) r = float(63.75 * p.rng().uniform());
  input.state().set_rates(rates);
  p.set_learning(true);
  return {&p.monitor_spikes(input), &p.monitor_spikes(exc), &p.monitor_spikes(inh), &plastic, &exc,
          {plastic.matrix().weights().begin(), plastic.matrix().weights().end()}};
}

struct Outcome {
  std::vector<SpikeEvent> input, exc, inh;
  std::vector<float> initial_weights, weights;
  std::vector<double> theta;
  friend bool operator==(const Outcome&, const Outcome&) = default;
};

Outcome outcome_of(const SmallExpert& e) {
  Outcome o{e.input_spikes->events(), e.exc_spikes->events(), e.inh_spikes->events(), e.initial_weights,
            {e.plastic->matrix().weights().begin(), e.plastic->matrix().weights().end()}, {}};
  for (Index i = 0; i < kExcitatory; ++i) o.theta.push_back(e.exc->state().theta(i));
  return o;
}

PartitionConfig config_for(std::uint64_t key) { return {.dt_ms = 0.1, .seed = 77, .key = key}; }

constexpr std::size_t kPartitions = 5;
constexpr double kDurationMs = 1000;

std::vector<Outcome> run_simulator(unsigned threads) {
  Simulator simulator(threads);
  std::vector<SmallExpert> experts;
  for (std::uint64_t key = 0; key < kPartitions; ++key) experts.push_back(build_expert(simulator.add_partition(config_for(key))));
  simulator.run(kDurationMs / 2);
  simulator.run(kDurationMs / 2);
  std::vector<Outcome> out;
  for (const auto& e : experts) out.push_back(outcome_of(e));
  return out;
}

TEST(Determinism, OneAndTwoThreadsGiveBitIdenticalSpikesAndWeights) {
  const auto single = run_simulator(1);
  const auto dual = run_simulator(2);
  const auto more_threads_than_cores = run_simulator(4);
  ASSERT_EQ(single.size(), kPartitions);
  for (std::size_t k = 0; k < kPartitions; ++k) {
    // The network is alive, or identical rasters would prove nothing.
    ASSERT_GT(single[k].exc.size(), 5u) << "partition " << k;
    ASSERT_GT(single[k].inh.size(), 0u) << "partition " << k;
    ASSERT_NE(single[k].weights, single[k].initial_weights) << "STDP changed no weight in partition " << k;
    EXPECT_TRUE(single[k].input == dual[k].input) << "input raster of partition " << k;
    EXPECT_TRUE(single[k].exc == dual[k].exc) << "excitatory raster of partition " << k;
    EXPECT_TRUE(single[k].inh == dual[k].inh) << "inhibitory raster of partition " << k;
    EXPECT_TRUE(single[k].weights == dual[k].weights) << "weights of partition " << k;  // bitwise float ==
    EXPECT_TRUE(single[k].theta == dual[k].theta) << "theta of partition " << k;
    EXPECT_TRUE(single[k] == more_threads_than_cores[k]) << "partition " << k << " with 4 threads";
  }
  std::size_t exc_spikes = 0;
  for (const auto& o : single) exc_spikes += o.exc.size();
  RecordProperty("excitatory_spikes", std::to_string(exc_spikes));
  // Different keys are different experts.
  for (std::size_t k = 1; k < kPartitions; ++k) EXPECT_FALSE(single[k].exc == single[0].exc) << "partition " << k;
}

TEST(Determinism, APartitionGivesTheSameResultAloneAndInASimulator) {
  const auto together = run_simulator(2);
  for (std::uint64_t key = 0; key < kPartitions; ++key) {
    Partition alone(config_for(key));
    const SmallExpert e = build_expert(alone);
    alone.run(kDurationMs);  // one call instead of two halves: the same steps
    EXPECT_TRUE(outcome_of(e) == together[key]) << "partition " << key;
  }
}

TEST(ParallelFor, RunsEveryTaskExactlyOnce) {
  for (unsigned threads : {1u, 2u, 3u}) {
    std::vector<std::atomic<int>> hits(97);
    parallel_for(hits.size(), threads, [&](std::size_t i) { hits[i].fetch_add(1); });
    for (std::size_t i = 0; i < hits.size(); ++i) EXPECT_EQ(hits[i].load(), 1) << "task " << i << ", threads " << threads;
  }
}

TEST(ParallelFor, RethrowsTheErrorOfATask) {
  for (unsigned threads : {1u, 2u}) {
    EXPECT_THROW(parallel_for(10, threads,
                              [](std::size_t i) {
                                if (i == 6) throw ParameterError("task 6 failed");
                              }),
                 ParameterError)
        << threads << " threads";
  }
}

TEST(ParallelFor, RethrowsTheErrorOfTheLowestFailedTaskWhateverTheTiming) {
  // Task 3 fails late, task 7 at once: one thread reports task 3, and so must every thread count,
  // having run every task before it.
  for (unsigned threads : {1u, 2u, 4u}) {
    std::vector<std::atomic<int>> ran(20);
    std::string message;
    try {
      parallel_for(ran.size(), threads, [&](std::size_t i) {
        ran[i].fetch_add(1);
        if (i == 3) {
          std::this_thread::sleep_for(std::chrono::milliseconds(50));
          throw ParameterError("task 3 failed");
        }
        if (i == 7) throw ParameterError("task 7 failed");
      });
    } catch (const ParameterError& e) {
      message = e.what();
    }
    EXPECT_EQ(message, "task 3 failed") << threads << " threads";
    for (std::size_t i = 0; i <= 3; ++i) EXPECT_EQ(ran[i].load(), 1) << "task " << i << ", threads " << threads;
  }
}

}  // namespace
