// A plasticity rule the library knows nothing about, in the test's own code: MatrixProjection is
// instantiated for it from the headers (the shipped rules' instantiations are compiled into the
// library), and it sees every arrival after its weight is delivered, in both delivery paths.
#include <gtest/gtest.h>

#include <vector>

#include "../support/input_probe.hpp"
#include "../support/time_step.hpp"
#include "neuroshard/models/all.hpp"

namespace {

using namespace neuroshard;
using namespace neuroshard::models;
using test_support::InputProbe;
using test_support::kDt;

// Every arrival adds `increment` to its synapse's weight after delivering it; target spikes are
// counted (the probe never fires, so none).
struct AddOnArrival {
  float increment = 0.5f;
  std::size_t groups_told = 0, target_spikes = 0;

  struct Update {
    float increment;
    void operator()(std::uint32_t, Index, float& w) const { w += increment; }
  };
  void attach(const SynapseMatrix&, const TimeGrid&) {}
  Update begin_step(SynapseMatrix&, const StepContext&) { return {increment}; }
  void on_arrivals(std::size_t, std::size_t count, Step) { groups_told += count; }
  void on_post(SynapseMatrix&, Index, Step) { ++target_spikes; }
};
static_assert(PlasticityRule<AddOnArrival>);

// Source 0 fires at step 1, source 1 at steps 2 and 5; every synapse has a delay of 3 steps.
void expect_rule_applied(bool whole_rows) {
  Partition p({.dt_ms = kDt});
  auto& source = p.add_population<SpikeListSource>("source", 2, {.spikes = {{1 * kDt, 0}, {2 * kDt, 1}, {5 * kDt, 1}}});
  auto& probe = p.add_population<InputProbe>("probe", 3);
  auto& projection = p.connect(source, probe, "in", Dense{Eigen::MatrixXf::Ones(2, 3), {}, 3 * kDt}, AddOnArrival{});
  projection.set_whole_row_delivery(whole_rows);
  auto& in = p.monitor_state(probe, "in", {0, 1, 2});
  p.set_learning(true);
  p.run_steps(12);
  // Each arrival delivers the weight it finds: 1, then 1.5 for source 1's second spike.
  for (Index j = 0; j < 3; ++j) {
    EXPECT_EQ(in.at(4, j), 1.f) << "target " << j;
    EXPECT_EQ(in.at(5, j), 1.f) << "target " << j;
    EXPECT_EQ(in.at(8, j), 1.5f) << "target " << j;
  }
  Eigen::MatrixXf expected(2, 3);
  expected << 1.5f, 1.5f, 1.5f, 2.f, 2.f, 2.f;
  EXPECT_EQ(dense_weights(projection.matrix()), expected);
  // Told by delay group: on whole rows a spike's one group; synapse by synapse, each of its groups
  // of delay 0 .. 3 steps (those of other delays are empty here).
  EXPECT_EQ(projection.rule().groups_told, whole_rows ? 3u : 3u * 4u);
  EXPECT_EQ(projection.rule().target_spikes, 0u);
}

TEST(PluginRule, SeesEveryArrivalAfterItsWeightIsDelivered) { expect_rule_applied(false); }
TEST(PluginRule, SeesEveryArrivalOnWholeRowsToo) { expect_rule_applied(true); }

}  // namespace
