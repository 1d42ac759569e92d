// The forms of an expert are rewrites of its spec: the same populations, projections and
// monitors in the same order, the input population kept, every other model replaced by its twin
// (hw/twins.hpp), learning dropped; a population whose model has no twin is refused by name.
#include <gtest/gtest.h>

#include <string>
#include <type_traits>
#include <vector>

#include "../support/error_message.hpp"
#include "neuroshard/core/partition.hpp"
#include "neuroshard/ensemble/expert_spec.hpp"
#include "neuroshard/hw/expert_forms.hpp"
#include "neuroshard/hw/twins.hpp"
#include "neuroshard/models/lif_curr.hpp"

namespace {

using namespace neuroshard;
using test_support::message_of;

static_assert(std::is_same_v<hw::Twins<models::LifCondAdaptive>::Current, hw::FloatCompartment>);
static_assert(std::is_same_v<hw::Twins<models::LifCond>::FixedConductance, hw::FixedConductanceCompartment>);
static_assert(std::is_same_v<hw::Twins<hw::FloatCompartment>::Fixed, hw::FixedCompartment>);

// A plastic expert (its forms are static) with per-synapse delays and theta.
NetworkSpec plastic_expert() {
  Eigen::MatrixXf w(6, 4), d(6, 4);
  for (Eigen::Index k = 0; k < w.size(); ++k) {
    w(k) = 0.04f * float(k % 7);
    d(k) = 0.7f * float(k % 5);
  }
  const std::vector<float> theta{20.f, 24.f, 28.f, 31.f};
  return ensemble::expert_spec({.inputs = 6, .excitatory = 4}, {.dt_ms = 0.1}, models::Dense{w, d}, theta);
}

template <class Excitatory, class Inhibitory>
void expect_rewrite_of(const NetworkSpec& reference, const NetworkSpec& form, const std::string& port_into_exc,
                       double dt_ms) {
  ASSERT_EQ(form.populations.size(), reference.populations.size());
  for (std::size_t k = 0; k < form.populations.size(); ++k) {
    EXPECT_EQ(form.populations[k].name, reference.populations[k].name);
    EXPECT_EQ(form.populations[k].size, reference.populations[k].size);
  }
  EXPECT_TRUE(form.population("input").model.is<models::PoissonSource>());
  EXPECT_TRUE(form.population("exc").model.is<Excitatory>());
  EXPECT_TRUE(form.population("inh").model.is<Inhibitory>());
  EXPECT_TRUE(form.population("exc").values.empty());  // theta is in the twin's thresholds
  ASSERT_EQ(form.projections.size(), reference.projections.size());
  for (std::size_t k = 0; k < form.projections.size(); ++k) {
    EXPECT_EQ(form.projections[k].source, reference.projections[k].source);
    EXPECT_EQ(form.projections[k].target, reference.projections[k].target);
    EXPECT_FALSE(form.projections[k].wiring.plastic());
  }
  EXPECT_EQ(form.projection("input", "exc").port, port_into_exc);
  ASSERT_EQ(form.monitors.size(), reference.monitors.size());
  for (std::size_t k = 0; k < form.monitors.size(); ++k) {
    EXPECT_EQ(form.monitors[k].kind, reference.monitors[k].kind);
    EXPECT_EQ(form.monitors[k].population, reference.monitors[k].population);
  }
  EXPECT_DOUBLE_EQ(form.partition.dt_ms, dt_ms);
  EXPECT_NO_THROW(Partition{form});
}

}  // namespace

TEST(Forms, EachFormIsARewriteOfTheExpertsSpec) {
  const NetworkSpec reference = plastic_expert();
  ASSERT_TRUE(reference.projection("input", "exc").wiring.plastic());
  const hw::ExpertForms forms = hw::expert_forms({"e", reference}, hw::builtin_profile("loihi2"));
  // The longest delay, 2.8 ms = 28 steps of 0.1 ms, fits the axon delays: the reference step.
  const double dt = forms.current.report.hw_dt_ms;
  EXPECT_DOUBLE_EQ(dt, 0.1);
  expect_rewrite_of<hw::FloatCompartment, hw::FloatCompartment>(reference, forms.current.spec, "a_in", dt);
  expect_rewrite_of<hw::FixedCompartment, hw::FixedCompartment>(reference, forms.fixed.spec, "a_in", dt);
  ASSERT_TRUE(forms.fixed_conductance);
  expect_rewrite_of<hw::FixedConductanceCompartment, hw::FixedConductanceCompartment>(
      reference, forms.fixed_conductance->spec, "ge", dt);
  EXPECT_EQ(forms.fixed_conductance->spec.projection("inh", "exc").port, "gi");
  EXPECT_TRUE(forms.fixed.spec.projection("input", "exc").wiring.is<hw::FixedDense>());
  EXPECT_TRUE(forms.fixed.spec.projection("exc", "inh").wiring.is<hw::FixedOneToOne>());
  EXPECT_TRUE(forms.fixed.spec.projection("inh", "exc").wiring.is<hw::FixedAllToAllButSelf>());
  // The reference form is the spec as given.
  EXPECT_EQ(&forms.spec(hw::Backend::FloatConductance), &forms.reference);
}

TEST(Forms, APopulationWithoutATwinIsRefusedByName) {
  NetworkSpec spec = plastic_expert();
  spec.add_population<models::LifCurr>("readout", 4);
  spec.connect("exc", "readout", "i_syn", models::OneToOne{1.0f});
  const std::string message =
      message_of<ParameterError>([&] { hw::map_to_current(spec, hw::builtin_profile("loihi1")); });
  EXPECT_NE(message.find("population 'readout': its model 'lif_curr' has no float-current twin"), std::string::npos)
      << message;
}

TEST(Forms, AFormTheExpertWasNotGivenIsRefused) {
  const hw::ExpertForms forms = hw::expert_forms({"e1", plastic_expert()}, hw::builtin_profile("loihi1"));
  EXPECT_FALSE(forms.fixed_conductance);
  const std::string message = message_of<ParameterError>([&] { forms.spec(hw::Backend::FixedConductance); });
  EXPECT_NE(message.find("expert 'e1' has no fixed-point conductance model"), std::string::npos) << message;
}
