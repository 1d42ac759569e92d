#include "neuroshard/ensemble/expert_spec.hpp"

#include "neuroshard/models/expected_drive.hpp"

namespace neuroshard::ensemble {

NetworkSpec expert_spec(const ExpertShape& shape, const PartitionConfig& partition, const models::Dense& input,
                        std::span<const float> theta_mv, ExpertDrive drive, bool plastic) {
  if (!theta_mv.empty() && theta_mv.size() != shape.excitatory)
    fail_parameter("expert: {} theta values, expected one per excitatory neuron ({})", theta_mv.size(),
                   shape.excitatory);
  if (drive == ExpertDrive::ExpectedDrive && plastic)
    fail_parameter("expert: an expected-drive expert cannot learn (it has no input spikes); build it frozen");
  NetworkSpec spec{.partition = partition};
  if (drive == ExpertDrive::ExpectedDrive)
    spec.add_population<models::RateSource>("input", shape.inputs);
  else
    spec.add_population<models::PoissonSource>("input", shape.inputs);
  auto& exc = spec.add_population<models::LifCondAdaptive>("exc", shape.excitatory, shape.exc);
  if (!theta_mv.empty()) exc.set_values("theta", {theta_mv.begin(), theta_mv.end()});
  spec.add_population<models::LifCond>("inh", shape.excitatory, shape.inh);
  if (drive == ExpertDrive::ExpectedDrive)
    spec.connect("input", "exc", "ge", models::ExpectedDrive{input.weights});
  else if (plastic)
    spec.connect("input", "exc", "ge", input, models::TraceStdp{shape.stdp});
  else
    spec.connect("input", "exc", "ge", input);
  spec.connect("exc", "inh", "ge", models::OneToOne{shape.w_exc_to_inh});
  spec.connect("inh", "exc", "gi", models::AllToAllButSelf{shape.w_inh_to_exc});
  spec.monitor({MonitorKind::SpikeCounts, "exc"});
  spec.monitor({MonitorKind::FirstSpikes, "exc"});
  return spec;
}

ExpertParts expert_parts(Partition& partition) {
  auto* plastic = dynamic_cast<MatrixProjection<models::TraceStdp>*>(partition.projections().front().get());
  if (!plastic) fail_parameter("expert: the input projection is not plastic (the expert was built frozen)");
  return {partition.population_as<models::PoissonSource>("input"),
          partition.population_as<models::LifCondAdaptive>("exc"),
          partition.population_as<models::LifCond>("inh"),
          *plastic,
          partition.monitor_as<SpikeCountMonitor>(kExpertCountMonitor),
          partition.monitor_as<FirstSpikeMonitor>(kExpertFirstSpikeMonitor)};
}

}  // namespace neuroshard::ensemble
