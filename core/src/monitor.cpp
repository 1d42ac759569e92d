#include "neuroshard/core/monitor.hpp"

namespace neuroshard {

StateTraceMonitor::StateTraceMonitor(const PopulationBase& population, std::string_view variable,
                                     std::vector<Index> neurons)
    : population_(population), variable_(population.variable_index(variable)), neurons_(std::move(neurons)) {
  for (Index i : neurons_)
    if (i >= population.size())
      fail_parameter("state monitor of '{}': neuron {} out of range, expected < {}", population.name(), i,
                     population.size());
}

}  // namespace neuroshard
