// The hardware layer takes the expert as its spec (ensemble::expert_spec) and reads every value
// from it: weights, delays, theta, neuron parameters, couplings and step; a spec of another shape
// is refused naming what is missing.
#include <gtest/gtest.h>

#include <string>

#include "../support/error_message.hpp"
#include "neuroshard/ensemble/expert_spec.hpp"
#include "neuroshard/hw/expert_network.hpp"

namespace {

using namespace neuroshard;
using test_support::message_of;

const ensemble::ExpertShape kShape{.inputs = 5, .excitatory = 3, .exc = {.tau_m_ms = 90}, .w_exc_to_inh = 9.5f};

models::Dense synapses() {
  Eigen::MatrixXf w(5, 3), d(5, 3);
  for (Eigen::Index k = 0; k < w.size(); ++k) {
    w(k) = 0.05f * float(k);
    d(k) = 0.5f * float(k % 4);
  }
  return {w, d};
}

TEST(ExpertSpec, TheHardwareLayerReadsTheExpertFromItsSpec) {
  const std::vector<float> theta{21.f, 22.5f, 30.f};
  const NetworkSpec spec = ensemble::expert_spec(kShape, {.dt_ms = 0.1}, synapses(), theta,
                                                 ensemble::ExpertDrive::Spikes, false);
  const hw::ExpertNetwork e = hw::expert_network(spec, "expert-0007");
  EXPECT_EQ(e.name, "expert-0007");
  EXPECT_TRUE(e.input_weights.isApprox(synapses().weights, 0.f));
  EXPECT_TRUE(e.input_delays_ms.isApprox(synapses().delays_ms, 0.f));
  EXPECT_EQ(e.theta_mv, theta);
  EXPECT_EQ(e.excitatory.tau_m_ms, 90);
  EXPECT_EQ(e.excitatory_to_inhibitory, 9.5f);
  EXPECT_EQ(e.inhibitory_to_excitatory, ensemble::ExpertShape{}.w_inh_to_exc);
  EXPECT_EQ(e.dt_ms, 0.1);
}

TEST(ExpertSpec, WithoutTrainedThetaEveryNeuronHasTheInitialOne) {
  const hw::ExpertNetwork e = hw::expert_network(ensemble::expert_spec(kShape, {}, synapses()));
  EXPECT_EQ(e.theta_mv, std::vector<float>(3, float(kShape.exc.theta_init_mv)));
}

TEST(ExpertSpec, ASpecOfAnotherShapeIsRefusedNamingWhatIsMissing) {
  NetworkSpec spec = ensemble::expert_spec(kShape, {}, synapses());
  spec.projections.pop_back();  // inh -> exc
  const std::string no_inhibition = message_of<ParameterError>([&] { hw::expert_network(spec, "e1"); });
  EXPECT_NE(no_inhibition.find("expert 'e1': no all_to_all_but_self projection inh -> exc (port gi)"), std::string::npos)
      << no_inhibition;
  spec.populations.pop_back();  // inh
  const std::string no_inh = message_of<ParameterError>([&] { hw::expert_network(spec, "e2"); });
  EXPECT_NE(no_inh.find("no population of model 'lif_cond' (the inhibitory neurons)"), std::string::npos) << no_inh;
}

}  // namespace
