#include "neuroshard/hw/conductance_quantiser.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <map>
#include <set>

#include "neuroshard/hw/fixed_arithmetic.hpp"
#include "neuroshard/models/integration.hpp"
#include "form_rewrite.hpp"
#include "neuroshard/hw/expert_network.hpp"
#include "neuroshard/hw/twins.hpp"
#include "quantisation_common.hpp"

namespace neuroshard::hw {

namespace {

// 2^13 g units per leak conductance: g holds up to 1024 (60 coincident inhibitory spikes of 17)
// at a resolution of 1.2e-4, finer than one 8-bit weight step of any group.
constexpr int kConductanceShift = 13;
constexpr std::int32_t kMultiplierMax = 0xFFFF;  // 16-bit membrane multiplier
constexpr int kMembraneShiftMax = 40;

struct Potential {
  const char* what;
  double mv;
};

// The largest power-of-two scale at which every potential fits a 24-bit register.
double voltage_scale(const std::vector<Potential>& potentials, std::string& reason) {
  const Potential* widest = &potentials.front();
  for (const auto& p : potentials)
    if (std::abs(p.mv) > std::abs(widest->mv)) widest = &p;
  const int k = std::abs(widest->mv) > 0 ? int(std::floor(std::log2(fixed::kStateMax / std::abs(widest->mv)))) : 16;
  reason = fmt::format("the largest power of two at which {} ({} mV) fits 24 bits", widest->what, widest->mv);
  return std::ldexp(1.0, std::min(k, 20));
}

// dt / tau_m as multiplier / 2^shift with the multiplier in 16 bits, the shift as large as it allows.
void membrane_rate(double rate, FixedConductanceCompartment::Parameters& p, ConductancePopulationQuantisation& r) {
  int shift = 0;
  while (shift < kMembraneShiftMax && std::llround(rate * std::ldexp(1.0, shift + 1)) <= kMultiplierMax) ++shift;
  p.membrane_multiplier = r.membrane_multiplier = round_nearest(rate * std::ldexp(1.0, shift));
  p.membrane_shift = r.membrane_shift = shift;
  r.membrane_relative_error = (p.membrane_multiplier / std::ldexp(1.0, shift) - rate) / rate;
}

struct PopulationSource {
  double e_rest, e_exc, e_inh, v_reset, v_init, tau_m, tau_ge, tau_gi, refractory_ms;
  models::Integration conductances;
  std::vector<double> thresholds_mv;
  std::int32_t holdoff_steps;
};

void quantise_population(const PopulationSource& src, const FixedContext& c, FixedConductanceCompartment::Parameters& p,
                         ConductancePopulationQuantisation& r) {
  const double reference_dt = c.reference_dt_ms, hw_dt = c.hw_dt_ms;
  const std::int32_t substeps = c.substeps;
  const int accumulator_bits = int(c.profile.neurons.dendritic_accumulator_bits);
  std::vector<Potential> potentials{{"E_rest", src.e_rest}, {"E_exc", src.e_exc}, {"E_inh", src.e_inh},
                                    {"v_reset", src.v_reset}, {"v_init", src.v_init}};
  for (double t : src.thresholds_mv) potentials.push_back({"a threshold", t});
  const double scale = r.scale_per_mv = voltage_scale(potentials, r.scale_reason);
  p.e_rest = round_nearest(src.e_rest * scale);
  p.e_exc = round_nearest(src.e_exc * scale);
  p.e_inh = round_nearest(src.e_inh * scale);
  p.v_reset = round_nearest(src.v_reset * scale);
  p.v_init = round_nearest(src.v_init * scale);
  p.thresholds.clear();
  for (double t : src.thresholds_mv) {
    p.thresholds.push_back(round_nearest(t * scale));
    r.max_threshold_error_mv = std::max(r.max_threshold_error_mv, std::abs(p.thresholds.back() / scale - t));
  }
  r.distinct_thresholds = std::set<std::int32_t>(p.thresholds.begin(), p.thresholds.end()).size();
  p.conductance_shift = r.conductance_shift = kConductanceShift;
  p.dge = r.dge = quantise_decay(1 - models::decay_factor(src.conductances, src.tau_ge, reference_dt, "tau_ge_ms"),
                                 r.dge_relative_error);
  p.dgi = r.dgi = quantise_decay(1 - models::decay_factor(src.conductances, src.tau_gi, reference_dt, "tau_gi_ms"),
                                 r.dgi_relative_error);
  membrane_rate(reference_dt / src.tau_m, p, r);
  p.substeps = r.substeps = substeps;
  p.refractory_steps = r.refractory_steps = models::duration_steps(src.refractory_ms, hw_dt, "refractory_ms");
  p.holdoff_steps = r.holdoff_steps = src.holdoff_steps;
  p.accumulator_bits = accumulator_bits;
}

}  // namespace

FixedConductanceForm quantise_conductance(const NetworkSpec& reference, const NetworkSpec& mapped,
                                          const ResourceProfile& profile, const QuantiserOptions& o) {
  expert_network(reference);  // checks the expert's shape, naming what is wrong
  if (!profile.neurons.programmable_neurons)
    fail_parameter("the conductance-based expert needs programmable neurons; profile '{}' has none (use the "
                   "current-based mapping)", profile.name);
  require_weight_bits(profile, o);
  const double reference_dt = reference.partition.dt_ms, hw_dt = mapped.partition.dt_ms;
  const double ratio = hw_dt / reference_dt;
  const auto substeps = static_cast<std::int32_t>(std::llround(ratio));
  if (substeps < 1 || std::abs(ratio - substeps) > 1e-9)
    fail_parameter("hardware step {} ms is not a whole multiple of the reference step {} ms", hw_dt, reference_dt);
  if (mapped.projections.size() != reference.projections.size())
    fail_parameter("the mapped network has {} projections, the expert {}", mapped.projections.size(),
                   reference.projections.size());
  for (std::size_t k = 0; k < mapped.projections.size(); ++k) {
    const auto &a = reference.projections[k], &b = mapped.projections[k];
    if (a.source != b.source || a.target != b.target)
      fail_parameter("the mapped network's projection {} is {} -> {}, the expert's {} -> {}", k, b.source, b.target,
                     a.source, a.target);
  }

  FixedConductanceForm f;
  ConductanceQuantisationReport& report = f.report;
  report.options = o;
  const int accumulator_bits = int(profile.neurons.dendritic_accumulator_bits);
  report.accumulator_limit = (std::int64_t{1} << (accumulator_bits - 1)) - 1;

  // Populations, model by model.
  f.spec = empty_form(reference, hw_dt);
  std::map<std::string, double, std::less<>> units;
  for (const PopulationSpec& p : reference.populations) {
    const FixedContext context{profile, o, report_name(p.name), reference_dt, hw_dt, substeps, 0, {}};
    visit_twinned_model(p.model, [&]<class M>() {
      if constexpr (requires { typename Twins<M>::FixedConductance; }) {
        ConductancePopulationQuantisation r;
        r.name = context.name;
        auto twin = Twins<M>::fixed_conductance(p.model.parameters<M>(), p, context, r);
        f.spec.add(PopulationSpec{p.name, p.size, ModelSpec::of<typename Twins<M>::FixedConductance>(twin.parameters)});
        units[p.name] = twin.units_per_weight;
        report.populations.push_back(std::move(r));
      }
    });
    if (!units.contains(p.name)) keep_source(reference, p, "fixed-point conductance", f.spec);
  }

  // Synapse groups: conductance jumps in g units of their target, at the mapped network's delays.
  std::vector<FixedGroup> groups;
  for (std::size_t k = 0; k < reference.projections.size(); ++k) {
    const ProjectionSpec& j = reference.projections[k];
    const Wiring wiring = j.wiring.without_rule();
    const std::string port = j.port == "ge" ? "g_e" : j.port == "gi" ? "g_i" : j.port;
    const WiringContext context{profile, o, fmt::format("{} -> {} {}", report_name(j.source), report_name(j.target), port),
                                hw_dt, units.at(j.target), reference.population(j.source).size,
                                reference.population(j.target).size, &mapped.projections[k].wiring};
    const bool twinned = visit_twinned_wiring(wiring, [&]<class C>() {
      groups.push_back(WiringTwins<C>::fixed(wiring.connectivity<C>(), context));
      f.spec.add(ProjectionSpec{j.source, j.target, j.port, groups.back().wiring});
    });
    if (!twinned)
      fail_parameter("projection {} -> {}: its connectivity '{}' has no fixed-point twin", j.source, j.target,
                     wiring.name());
  }

  for (FixedGroup& g : groups) {
    g.report.unit = "leak conductances per step";
    if (g.report.worst_case_step_input > report.accumulator_limit)
      report.notes.push_back(fmt::format("{}: if every source fired in one step the input ({} units) would wrap the "
                                         "{}-bit accumulator", g.report.name, g.report.worst_case_step_input,
                                         accumulator_bits));
    if (g.report.clipped) report.notes.push_back(fmt::format("{}: {} weights clipped", g.report.name, g.report.clipped));
    report.groups.push_back(g.report);
  }
  report.notes.push_back(fmt::format("the reference's {} ms Euler step runs {} times per {} ms hardware step; input "
                                     "arrives at hardware steps, spikes are tested once per hardware step",
                                     reference_dt, substeps, hw_dt));
  return f;
}

// --- The fixed-point conductance twins (twins.hpp).

FixedTwin<FixedConductanceCompartment::Parameters> Twins<models::LifCondAdaptive>::fixed_conductance(
    const Parameters& x, const PopulationSpec& population, const FixedContext& c,
    ConductancePopulationQuantisation& report) {
  PopulationSource exc{x.e_rest_mv, x.e_exc_mv, x.e_inh_mv, x.v_reset_mv, x.v_init_mv, x.tau_m_ms,
                       x.tau_ge_ms, x.tau_gi_ms, x.refractory_ms, x.conductances, {}, 0};
  const auto* theta = population.find_values("theta");
  for (std::size_t i = 0; i < population.size; ++i)
    exc.thresholds_mv.push_back(x.v_thresh_mv - x.theta_offset_mv +
                                (theta ? theta->values[i] : double(static_cast<float>(x.theta_init_mv))));
  // The timer: a spike needs more steps than this since the last one.
  exc.holdoff_steps = static_cast<std::int32_t>(std::floor(x.timer_threshold_ms / (x.timer_rate * c.hw_dt_ms) + 1e-9));
  FixedTwin<FixedConductanceCompartment::Parameters> twin;
  quantise_population(exc, c, twin.parameters, report);
  twin.units_per_weight = std::ldexp(1.0, kConductanceShift);
  return twin;
}

FixedTwin<FixedConductanceCompartment::Parameters> Twins<models::LifCond>::fixed_conductance(
    const Parameters& y, const PopulationSpec&, const FixedContext& c, ConductancePopulationQuantisation& report) {
  const PopulationSource inh{y.e_rest_mv, y.e_exc_mv, y.e_inh_mv, y.v_reset_mv, y.v_init_mv, y.tau_m_ms,
                             y.tau_ge_ms, y.tau_gi_ms, y.refractory_ms, y.conductances, {y.v_thresh_mv}, 0};
  FixedTwin<FixedConductanceCompartment::Parameters> twin;
  quantise_population(inh, c, twin.parameters, report);
  twin.units_per_weight = std::ldexp(1.0, kConductanceShift);
  return twin;
}

nlohmann::json ConductanceQuantisationReport::to_json() const {
  using nlohmann::json;
  json populations_json = json::array(), groups_json = json::array();
  for (const auto& p : populations)
    populations_json.push_back({{"name", p.name},
                                {"scale_per_mv", p.scale_per_mv},
                                {"scale_reason", p.scale_reason},
                                {"conductance_shift", p.conductance_shift},
                                {"dge", p.dge},
                                {"dgi", p.dgi},
                                {"dge_relative_error", p.dge_relative_error},
                                {"dgi_relative_error", p.dgi_relative_error},
                                {"membrane_multiplier", p.membrane_multiplier},
                                {"membrane_shift", p.membrane_shift},
                                {"membrane_relative_error", p.membrane_relative_error},
                                {"substeps", p.substeps},
                                {"refractory_steps", p.refractory_steps},
                                {"holdoff_steps", p.holdoff_steps},
                                {"distinct_thresholds", p.distinct_thresholds},
                                {"max_threshold_error_mv", p.max_threshold_error_mv}});
  for (const auto& g : groups) groups_json.push_back(g.to_json());
  return {{"model", "conductance (programmable neurons)"},
          {"weight_bits", options.weight_bits},
          {"accumulator_limit", accumulator_limit},
          {"populations", populations_json},
          {"groups", groups_json},
          {"notes", notes}};
}

}  // namespace neuroshard::hw
