#pragma once
// The hardware compiler: experts in, a hardware report out. For every expert: map it onto
// current-based compartments, build its graph, allocate cores for all experts together, then
// quantise each expert with its cores known (the threshold limit is per core). The report keeps
// every form of every expert, so the fixed-point model can be run in place of the float one,
// and measure_queries adds the energy and time of real queries, counted while they run.
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "neuroshard/hw/allocator.hpp"
#include "neuroshard/hw/current_mapping.hpp"
#include "neuroshard/hw/energy_model.hpp"
#include "neuroshard/hw/expert_forms.hpp"
#include "neuroshard/hw/network_graph.hpp"
#include "neuroshard/hw/presentation.hpp"
#include "neuroshard/hw/quantiser.hpp"
#include "neuroshard/hw/resource_profile.hpp"

namespace neuroshard::hw {

struct CompileOptions {
  MappingOptions mapping{};
  QuantiserOptions quantiser{};    // its threshold policy is also the allocation's
  AllocationOptions allocation{};  // placement
};

struct CompiledExpert {
  ExpertForms forms;
  NetworkGraph graph;
};

struct HardwareReport {
  ResourceProfile profile;
  CompileOptions options;
  std::vector<CompiledExpert> experts;
  Allocation allocation;
  std::optional<CostReport> queries;  // set by measure_queries
  Backend queries_backend = Backend::FixedCurrent;  // the model whose operations were priced

  nlohmann::json to_json() const;
  std::string to_table() const;
};

HardwareReport compile(std::span<const NamedExpert> experts, const ResourceProfile& profile,
                       const CompileOptions& options = {});

// Presents every query (input rates, Hz per input) to every expert's fixed-point model (current
// or, on programmable neurons, conductance) on its allocated cores, counts the operations, and
// stores their price in report.queries.
const CostReport& measure_queries(HardwareReport& report, std::span<const std::vector<float>> query_rates,
                                  const PresentationSchedule& schedule = {}, std::uint64_t seed = 1,
                                  Backend backend = Backend::FixedCurrent);

}  // namespace neuroshard::hw
