// Monitors record what happened in each step, after the reset, and change nothing.
#include <gtest/gtest.h>

#include <vector>

#include "../support/time_step.hpp"
#include "../support/input_probe.hpp"
#include "neuroshard/models/all.hpp"

namespace {

using namespace neuroshard;
using namespace neuroshard::models;
using test_support::InputProbe;

using neuroshard::test_support::kDt;

// Source firing script: (step, source) in the order the source emits them within a step.
const std::vector<SpikeEvent> kScript{{0, 2}, {0, 0}, {3, 1}, {3, 2}, {4, 2}, {9, 0}, {9, 1}, {9, 2}};

SpikeListSource::Parameters script_parameters() {
  SpikeListSource::Parameters p;
  for (const SpikeEvent& e : kScript) p.spikes.push_back({e.step * kDt, e.neuron});
  return p;
}

TEST(Monitors, SpikeCountsPerNeuronAndRestart) {
  Partition p({.dt_ms = kDt});
  auto& source = p.add_population<SpikeListSource>("source", 4, script_parameters());
  auto& counts = p.monitor_spike_counts(source);
  p.run_steps(5);
  EXPECT_EQ(std::vector<std::uint32_t>(counts.counts().begin(), counts.counts().end()),
            (std::vector<std::uint32_t>{1, 1, 3, 0}));
  EXPECT_EQ(counts.total(), 5u);
  counts.restart();
  EXPECT_EQ(counts.total(), 0u);
  p.run_steps(10);
  EXPECT_EQ(std::vector<std::uint32_t>(counts.counts().begin(), counts.counts().end()),
            (std::vector<std::uint32_t>{1, 1, 1, 0}));
  EXPECT_EQ(counts.total(), 3u);
}

// A window that leaves out what follows it (an image's spikes without the rest after it): the
// steps run while paused are not counted, the counts are kept, and restart() counts again.
TEST(Monitors, SpikeCountsLeaveOutTheStepsRunWhilePaused) {
  Partition p({.dt_ms = kDt});
  auto& source = p.add_population<SpikeListSource>("source", 4, script_parameters());
  auto& counts = p.monitor_spike_counts(source);
  p.run_steps(4);  // steps 0..3: sources 0, 2 at 0; 1, 2 at 3
  counts.pause();
  EXPECT_FALSE(counts.counting());
  p.run_steps(6);  // steps 4..9, left out: 2 at 4; 0, 1, 2 at 9
  EXPECT_EQ(std::vector<std::uint32_t>(counts.counts().begin(), counts.counts().end()),
            (std::vector<std::uint32_t>{1, 1, 2, 0}));
  counts.restart();  // zeroes and counts again
  EXPECT_TRUE(counts.counting());
  EXPECT_EQ(counts.total(), 0u);
  counts.pause();
  counts.resume();
  p.run_steps(10);
  EXPECT_EQ(counts.total(), 0u);  // the script has no spike after step 9
}

TEST(Monitors, FirstSpikesAreCountedFromTheRestartStep) {
  Partition p({.dt_ms = kDt});
  auto& source = p.add_population<SpikeListSource>("source", 4, script_parameters());
  auto& first = p.monitor_first_spikes(source);
  p.run_steps(4);  // steps 0..3: source 0 at 0, 1 at 3, 2 at 0 (and 3); 3 never
  EXPECT_EQ(std::vector<Step>(first.first_spikes().begin(), first.first_spikes().end()),
            (std::vector<Step>{0, 3, 0, FirstSpikeMonitor::kNoSpike}));
  first.restart(p.now());  // from step 4: source 2 at 4, 0 and 1 at 9
  p.run_steps(10);
  EXPECT_EQ(std::vector<Step>(first.first_spikes().begin(), first.first_spikes().end()),
            (std::vector<Step>{5, 5, 0, FirstSpikeMonitor::kNoSpike}));
}

TEST(Monitors, RasterHoldsEverySpikeInStepOrder) {
  Partition p({.dt_ms = kDt});
  auto& source = p.add_population<SpikeListSource>("source", 4, script_parameters());
  auto& raster = p.monitor_spikes(source);
  p.run_steps(20);
  // Within a step the source emits in increasing index order.
  const std::vector<SpikeEvent> expected{{0, 0}, {0, 2}, {3, 1}, {3, 2}, {4, 2}, {9, 0}, {9, 1}, {9, 2}};
  EXPECT_EQ(raster.events(), expected);
  raster.clear();
  EXPECT_TRUE(raster.events().empty());
  p.run_steps(5);
  EXPECT_TRUE(raster.events().empty());
}

TEST(Monitors, RasterOfARealNeuronMatchesItsThresholdCrossings) {
  // Two LifCurr neurons with different currents: both fire periodically, the stronger one more.
  Partition p({.dt_ms = kDt});
  LifCurr::Parameters params;
  params.i_offset_na = 3.0;
  auto& strong = p.add_population<LifCurr>("strong", 1, params);
  params.i_offset_na = 2.0;
  auto& weak = p.add_population<LifCurr>("weak", 1, params);
  auto& strong_spikes = p.monitor_spikes(strong);
  auto& weak_spikes = p.monitor_spikes(weak);
  auto& strong_v = p.monitor_state(strong, "v", {0});
  p.run(100);
  ASSERT_GT(weak_spikes.events().size(), 2u);
  EXPECT_GT(strong_spikes.events().size(), weak_spikes.events().size());
  // At a spike step the recorded voltage is already the reset value.
  for (const SpikeEvent& e : strong_spikes.events()) EXPECT_EQ(strong_v.at(std::size_t(e.step), 0), float(params.v_reset_mv));
}

TEST(Monitors, StateTraceRecordsChosenNeuronsInTheGivenOrder) {
  Partition p({.dt_ms = kDt});
  auto& source = p.add_population<SpikeListSource>("source", 4, script_parameters());
  auto& probe = p.add_population<InputProbe>("probe", 4);
  p.connect(source, probe, "in", OneToOne{2.5f});
  auto& trace = p.monitor_state(probe, "in", {2, 0, 2});  // order and repeats as asked
  p.run_steps(10);
  EXPECT_EQ(trace.steps_recorded(), 10u);
  EXPECT_EQ(trace.neurons(), (std::vector<Index>{2, 0, 2}));
  for (std::size_t s = 0; s < 10; ++s) {
    const auto fired = [&](Index i) {
      for (const SpikeEvent& e : kScript)
        if (e.step == Step(s) && e.neuron == i) return true;
      return false;
    };
    EXPECT_EQ(trace.at(s, 0), fired(2) ? 2.5 : 0.0) << "step " << s;
    EXPECT_EQ(trace.at(s, 1), fired(0) ? 2.5 : 0.0) << "step " << s;
    EXPECT_EQ(trace.at(s, 2), trace.at(s, 0));
  }
  auto& nobody = p.monitor_state(probe, "in", {});
  p.run_steps(3);
  EXPECT_EQ(nobody.steps_recorded(), 0u);
  EXPECT_EQ(trace.steps_recorded(), 13u);
}

TEST(Monitors, ObservingDoesNotChangeTheSimulation) {
  const auto run = [](bool observed) {
    Partition p({.dt_ms = kDt, .seed = 9});
    auto& input = p.add_population<PoissonSource>("input", 20, {.initial_rate_hz = 50.0});
    auto& exc = p.add_population<LifCond>("exc", 3);
    p.connect(input, exc, "ge", Dense{Eigen::MatrixXf::Constant(20, 3, 0.2f)});
    if (observed) {
      p.monitor_state(exc, "v", {0, 1, 2});
      p.monitor_state(exc, "ge", {1});
      p.monitor_spike_counts(input);
      p.monitor_spikes(exc);
    }
    p.run(200);
    auto& cond = static_cast<Population<LifCond>&>(p.population("exc"));
    return std::vector<float>(cond.state().v.begin(), cond.state().v.end());
  };
  EXPECT_EQ(run(false), run(true));
}

}  // namespace
