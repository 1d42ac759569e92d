// Schedule::ByPopulation (core/network_spec.hpp): a zero-delay projection into a later population
// acts in the same step; into itself or an earlier one, in the next; ByPhase stays one step per
// projection.
#include <gtest/gtest.h>

#include "neuroshard/core/partition.hpp"
#include "neuroshard/models/connectivity.hpp"
#include "neuroshard/models/nir_neurons.hpp"
#include "neuroshard/models/spike_list_source.hpp"

namespace neuroshard {
namespace {

// source (one spike at step 0) -> a -> b, and b -> a; each IF fires on any input (r dt = 1, threshold 0.5).
std::vector<Step> first_spikes(Schedule schedule) {
  NetworkSpec spec;
  spec.partition.dt_ms = 1.0;
  spec.partition.schedule = schedule;
  spec.add_population<models::SpikeListSource>("source", 1, {{{0.0, 0}}});
  const models::NirIf::Parameters fires{{1.0}, {0.5}, {}, {}, 1.0};
  spec.add_population<models::NirIf>("a", 1, fires);
  spec.add_population<models::NirIf>("b", 1, fires);
  spec.connect("source", "a", "u", models::OneToOne{1.0f});
  spec.connect("a", "b", "u", models::OneToOne{1.0f});
  spec.connect("b", "a", "u", models::OneToOne{1.0f});
  spec.monitor({MonitorKind::Spikes, "a"});
  spec.monitor({MonitorKind::Spikes, "b"});
  Partition partition(spec);
  partition.run_steps(4);
  std::vector<Step> steps;
  for (std::size_t m = 0; m < 2; ++m)
    for (const auto& e : partition.monitor_as<SpikeRasterMonitor>(m).events()) steps.push_back(e.step);
  return steps;  // a's spike steps, then b's
}

TEST(PartitionSchedule, ByPopulationDeliversToLaterPopulationsInTheSameStep) {
  // a at 0 (from the source), b at 0 (from a); b -> a runs back: a again at 1, b at 1, ...
  EXPECT_EQ(first_spikes(Schedule::ByPopulation), (std::vector<Step>{0, 1, 2, 3, 0, 1, 2, 3}));
}

TEST(PartitionSchedule, ByPhaseTakesOneStepPerProjection) {
  // The source fires at 0, a at 1, b at 2, a at 3 (b -> a).
  EXPECT_EQ(first_spikes(Schedule::ByPhase), (std::vector<Step>{1, 3, 2}));
}

}  // namespace
}  // namespace neuroshard
