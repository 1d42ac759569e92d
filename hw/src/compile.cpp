#include "neuroshard/hw/compile.hpp"

#include <nlohmann/json.hpp>

namespace neuroshard::hw {

namespace {

// Threshold mantissas before any per-core limit: the identity of each neuron's threshold.
std::vector<std::int32_t> unlimited_threshold_mantissas(const NetworkSpec& current, const ResourceProfile& profile,
                                                        const QuantiserOptions& options) {
  ResourceProfile unlimited = profile;
  unlimited.core.threshold_configurations = 0;
  return quantise(current, unlimited, options).spec.population("exc").model.parameters<FixedCompartment>().threshold_mantissas;
}

}  // namespace

HardwareReport compile(std::span<const NamedExpert> experts, const ResourceProfile& profile, const CompileOptions& options) {
  HardwareReport report{profile, options, {}, {}, std::nullopt};
  std::vector<NetworkGraph> graphs;
  for (const NamedExpert& e : experts) {
    CompiledExpert c;
    c.forms.name = e.name;
    c.forms.reference = e.spec;
    c.forms.current = map_to_current(e.spec, profile, options.mapping);
    auto ids = unlimited_threshold_mantissas(c.forms.current.spec, profile, options.quantiser);
    if (ids.size() == 1) ids.assign(c.forms.excitatory_size(), ids.front());
    c.graph = expert_graph(c.forms.current.spec, e.name, options.quantiser.weight_bits, std::move(ids));
    graphs.push_back(c.graph);
    report.experts.push_back(std::move(c));
  }
  AllocationOptions allocation = options.allocation;
  allocation.thresholds = options.quantiser.thresholds;  // one policy: split cores only if the quantiser asks
  report.allocation = allocate(graphs, profile, allocation);
  for (std::size_t i = 0; i < report.experts.size(); ++i) {
    auto& c = report.experts[i];
    const auto& core_of = report.allocation.partitions[i].core_of[c.graph.population_index("exc")];
    c.forms.fixed = quantise(c.forms.current.spec, profile, options.quantiser, {{"exc", core_of}});
    if (profile.neurons.programmable_neurons)
      c.forms.fixed_conductance =
          quantise_conductance(c.forms.reference, c.forms.current.spec, profile, options.quantiser);
  }
  return report;
}

const CostReport& measure_queries(HardwareReport& report, std::span<const std::vector<float>> query_rates,
                                  const PresentationSchedule& schedule, std::uint64_t seed, Backend backend) {
  if (backend != Backend::FixedCurrent && backend != Backend::FixedConductance)
    fail_parameter("measure_queries: only the fixed-point models run on cores, not '{}'", backend_name(backend));
  if (query_rates.empty()) fail_parameter("measure_queries: needs at least one query");
  std::vector<std::vector<ActivityRecord>> per_expert;
  for (std::size_t i = 0; i < report.experts.size(); ++i) {
    const auto& c = report.experts[i];
    const auto spikes = poisson_presentations(query_rates, schedule, c.forms.dt_ms(Backend::FloatCurrent), seed);
    const OperationCounting counting{c.graph, report.allocation, i, report.profile};
    per_expert.push_back(
        run_presentations(c.forms.spec(backend), spikes, query_rates.size(), schedule, &counting).activity);
  }
  // Experts run side by side within a query; queries follow one another.
  ActivityRecord all;
  for (std::size_t q = 0; q < query_rates.size(); ++q) {
    std::vector<ActivityRecord> side_by_side;
    for (const auto& e : per_expert) side_by_side.push_back(e[q]);
    const ActivityRecord query = merge(side_by_side);
    const std::uint64_t steps = all.counts.steps + query.counts.steps;
    all.counts += query.counts;
    all.counts.steps = steps;
    all.step_busy_ns.insert(all.step_busy_ns.end(), query.step_busy_ns.begin(), query.step_busy_ns.end());
  }
  report.queries_backend = backend;
  report.queries = price(all, report.profile, report.allocation.chips, tiles_in_use(report.allocation), query_rates.size());
  return *report.queries;
}

nlohmann::json HardwareReport::to_json() const {
  using nlohmann::json;
  json experts_json = json::array();
  for (const auto& c : experts)
    experts_json.push_back({{"name", c.forms.name},
                            {"inputs", c.forms.inputs()},
                            {"excitatory", c.forms.excitatory_size()},
                            {"mapping", c.forms.current.report.to_json()},
                            {"quantisation", c.forms.fixed.report.to_json()},
                            {"conductance_quantisation", c.forms.fixed_conductance
                                                             ? c.forms.fixed_conductance->report.to_json()
                                                             : json(nullptr)}});
  json out{{"profile", profile.to_json()},
           {"experts", experts_json},
           {"allocation", allocation.to_json()},
           {"queries", queries ? queries->to_json() : json(nullptr)},
           {"queries_model", queries ? json(backend_name(queries_backend)) : json(nullptr)}};
  return out;
}

std::string HardwareReport::to_table() const {
  std::string out = fmt::format("hardware report: {} expert{} on {} ({})\n\n", experts.size(),
                                experts.size() == 1 ? "" : "s", profile.name, profile.description);
  if (!experts.empty()) {
    const auto& m = experts.front().forms.current.report;
    out += fmt::format("time step: {} ms ({})\ntimer: {}\n", m.hw_dt_ms, m.time_step_reason, m.timer);
    const auto& q = experts.front().forms.fixed.report;
    for (const auto& p : q.populations) {
      out += fmt::format("{}: {:.1f} units/mV ({}), du {} dv {} (dv error {:+.2f} %), thresholds {} -> {} distinct\n",
                         p.name, p.scale_per_mv, p.scale_reason, p.du, p.dv, 100 * p.dv_relative_error,
                         p.thresholds.distinct_float, p.thresholds.distinct_fixed);
      if (!p.thresholds.representable) out += fmt::format("  threshold fallback: {}\n", p.thresholds.fallback);
    }
    const auto step_floor = [](const GroupQuantisation& g) {
      return g.step_floor_mv_per_step > 0 ? fmt::format(", each step's sum floored (< {:.3g} {})", g.step_floor_mv_per_step, g.unit)
                                          : std::string();
    };
    for (const auto& g : q.groups)
      out += fmt::format("{}: exponent {}, {} bits, relative rms error {:.4f}, {} weights zeroed{}\n", g.name, g.exponent,
                         g.weight_bits, g.relative_rms_error, g.zeroed, step_floor(g));
    if (const auto& fc = experts.front().forms.fixed_conductance) {
      out += "conductance model (programmable neurons):\n";
      for (const auto& p : fc->report.populations)
        out += fmt::format("  {}: {:.0f} units/mV, 2^{} units per leak conductance, dge {} dgi {}, dt/tau_m {} / 2^{} "
                           "({:+.4f} %), {} substeps, {} thresholds\n",
                           p.name, p.scale_per_mv, p.conductance_shift, p.dge, p.dgi, p.membrane_multiplier,
                           p.membrane_shift, 100 * p.membrane_relative_error, p.substeps, p.distinct_thresholds);
      for (const auto& g : fc->report.groups)
        out += fmt::format("  {}: exponent {}, {} bits, relative rms error {:.4f}, {} weights zeroed{}\n", g.name,
                           g.exponent, g.weight_bits, g.relative_rms_error, g.zeroed, step_floor(g));
    }
    out += "\n";
  }
  out += allocation.to_table();
  if (queries) {
    out += "\n";
    out += fmt::format("operations counted on the {} model\n", backend_name(queries_backend));
    out += queries->to_table();
  }
  return out;
}

}  // namespace neuroshard::hw
