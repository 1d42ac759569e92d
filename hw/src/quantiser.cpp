#include "neuroshard/hw/quantiser.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>

#include "neuroshard/hw/fixed_arithmetic.hpp"
#include "neuroshard/hw/threshold_clustering.hpp"
#include "form_rewrite.hpp"
#include "neuroshard/hw/twins.hpp"
#include "quantisation_common.hpp"

namespace neuroshard::hw {

namespace {

struct ScaleLimit {
  const char* what;
  double scale;
};

// The largest v-units-per-mV that keeps every quantity of a population inside its field.
double choose_scale(std::vector<ScaleLimit> limits, double v_min_mv, bool v_min_power_of_two, std::string& reason) {
  double scale = std::numeric_limits<double>::infinity();
  for (const auto& l : limits)
    if (std::isfinite(l.scale) && l.scale > 0 && l.scale < scale) {
      scale = l.scale;
      reason = l.what;
    }
  if (!std::isfinite(scale)) {
    scale = 1.0;
    reason = "nothing constrains the scale";
  }
  if (v_min_power_of_two && std::isfinite(v_min_mv) && v_min_mv < 0) {
    const int k = std::min(fixed::kStateBits - 1, int(std::floor(std::log2(-v_min_mv * scale + 1.0) + 1e-12)));
    const double lowered = (std::ldexp(1.0, k) - 1.0) / -v_min_mv;
    if (lowered < scale * (1 - 1e-12)) reason += fmt::format(", lowered so that v_min is -(2^{} - 1)", k);
    scale = lowered;
  }
  return scale;
}

double safe_ratio(double limit, double magnitude) {
  return magnitude > 0 ? limit / magnitude : std::numeric_limits<double>::infinity();
}

void quantise_decays(double du, double dv, FixedCompartment::Parameters& p, PopulationQuantisation& r) {
  p.du = r.du = quantise_decay(du, r.du_relative_error, fixed::kCurrentDecayOffset);
  p.dv = r.dv = quantise_decay(dv, r.dv_relative_error);
}

void quantise_bias(double bias_mv, double scale, FixedCompartment::Parameters& p, PopulationQuantisation& r) {
  const double units = bias_mv * scale;
  int e = 0;
  while (e < fixed::kBiasExponentMax && std::abs(round_nearest(units / std::ldexp(1.0, e))) > fixed::kBiasMantissaMax) ++e;
  const std::int32_t m = std::clamp(round_nearest(units / std::ldexp(1.0, e)), -fixed::kBiasMantissaMax, fixed::kBiasMantissaMax);
  p.bias_mantissas = {r.bias_mantissa = m};
  p.bias_exponents = {r.bias_exponent = e};
  r.bias_error_mv = fixed::bias_value(m, e) / scale - bias_mv;
}

void quantise_floor(double v_min_mv, double v_init_mv, double scale, bool power_of_two, FixedCompartment::Parameters& p,
                    PopulationQuantisation& r) {
  if (std::isfinite(v_min_mv)) {
    const double units = v_min_mv * scale;
    if (power_of_two) {
      const int k = std::min(fixed::kStateBits - 1, int(std::floor(std::log2(-units + 1.0) + 1e-9)));
      p.v_min = -((std::int32_t{1} << k) - 1);
    } else {
      p.v_min = std::max(round_nearest(units), -fixed::kStateMax);
    }
  } else {
    p.v_min = -fixed::kStateMax;
  }
  r.v_min = p.v_min;
  r.v_min_mv = p.v_min / scale;
  p.v_init = std::clamp(round_nearest(v_init_mv * scale), p.v_min, fixed::kStateMax);
}

// Threshold mantissas, then the per-core configuration limit.
void quantise_thresholds(const std::vector<double>& thresholds_mv, double scale, const ResourceProfile& profile,
                         ThresholdPolicy policy, std::span<const std::int32_t> core_of, FixedCompartment::Parameters& p,
                         PopulationQuantisation& r) {
  std::vector<std::int32_t> mantissas;
  for (double t : thresholds_mv)
    mantissas.push_back(std::clamp(round_nearest(t * scale / (1 << fixed::kThresholdShift)), 0, fixed::kThresholdMantissaMax));
  ThresholdQuantisation& q = r.thresholds;
  q.distinct_float = distinct_count(mantissas);
  q.configurations_per_core = profile.core.threshold_configurations;

  std::map<std::int32_t, std::vector<std::size_t>> members;  // core -> neurons
  for (std::size_t i = 0; i < mantissas.size(); ++i)
    members[core_of.empty() || mantissas.size() == 1 ? 0 : core_of[i]].push_back(i);
  const auto limit = static_cast<std::size_t>(profile.core.threshold_configurations);
  std::size_t clustered_cores = 0;
  for (auto& [core, neurons] : members) {
    std::vector<std::int32_t> values;
    for (std::size_t i : neurons) values.push_back(mantissas[i]);
    const std::size_t distinct = distinct_count(values);
    q.max_distinct_per_core = std::max(q.max_distinct_per_core, distinct);
    if (limit == 0 || distinct <= limit) continue;
    if (policy == ThresholdPolicy::SplitCores)
      fail_parameter("population '{}': core {} holds {} distinct thresholds but has {} threshold configurations; "
                     "allocate with the threshold split, or quantise with ThresholdPolicy::Cluster",
                     r.name, core, distinct, limit);
    const auto levels = cluster_levels(values, limit);
    for (std::size_t n = 0; n < neurons.size(); ++n) mantissas[neurons[n]] = levels[n];
    ++clustered_cores;
  }
  q.representable = clustered_cores == 0;
  if (!q.representable)
    q.fallback = fmt::format("{} of {} cores hold more than {} distinct thresholds (up to {}): each such core's thresholds "
                             "were replaced by its {} best levels (optimal 1-D k-means)",
                             clustered_cores, members.size(), limit, q.max_distinct_per_core, limit);
  q.distinct_fixed = distinct_count(mantissas);
  double sum = 0;
  for (std::size_t i = 0; i < mantissas.size(); ++i) {
    const double error = std::abs(fixed::threshold_value(mantissas[i]) / scale - thresholds_mv[i]);
    q.max_abs_error_mv = std::max(q.max_abs_error_mv, error);
    sum += error;
  }
  q.mean_abs_error_mv = sum / double(mantissas.size());
  p.threshold_mantissas = std::move(mantissas);
}

}  // namespace

std::int64_t round_weight(double x, WeightRounding rounding) {
  switch (rounding) {
    case WeightRounding::Floor: return static_cast<std::int64_t>(std::floor(x));
    case WeightRounding::TowardZero: return static_cast<std::int64_t>(std::trunc(x));
    case WeightRounding::Nearest: break;
  }
  return std::llround(x);
}

FixedForm quantise(const NetworkSpec& mapped, const ResourceProfile& profile, const QuantiserOptions& o,
                   const PopulationCores& cores) {
  require_weight_bits(profile, o);
  for (const auto& [name, core_of] : cores)
    if (core_of.size() != mapped.population(name).size)
      fail_parameter("the cores of population '{}' are {} entries, expected {} (one per neuron)", name, core_of.size(),
                     mapped.population(name).size);
  FixedForm f;
  QuantisationReport& report = f.report;
  report.options = o;
  report.accumulator_limit = (std::int64_t{1} << (profile.neurons.dendritic_accumulator_bits - 1)) - 1;
  const double dt = mapped.partition.dt_ms;

  // Network level: the largest weight into each population (its scale must hold it).
  std::map<std::string, double, std::less<>> largest;
  for (const ProjectionSpec& j : mapped.projections) {
    double w = 0;
    visit_twinned_wiring(j.wiring, [&]<class C>() { w = WiringTwins<C>::largest_weight(j.wiring.connectivity<C>()); });
    largest[j.target] = std::max(largest[j.target], w);
  }

  // Populations, model by model.
  f.spec = empty_form(mapped, dt);
  std::map<std::string, double, std::less<>> units;
  for (const PopulationSpec& p : mapped.populations) {
    const auto core = cores.find(p.name);
    const FixedContext context{profile, o, report_name(p.name), mapped.partition.dt_ms, dt, 1,
                               largest.contains(p.name) ? largest.at(p.name) : 0.0,
                               core == cores.end() ? std::span<const std::int32_t>() : std::span(core->second)};
    visit_twinned_model(p.model, [&]<class M>() {
      if constexpr (requires { typename Twins<M>::Fixed; }) {
        PopulationQuantisation r;
        r.name = context.name;
        auto twin = Twins<M>::fixed(p.model.parameters<M>(), p, context, r);
        f.spec.add(PopulationSpec{p.name, p.size, ModelSpec::of<typename Twins<M>::Fixed>(twin.parameters)});
        units[p.name] = twin.units_per_weight;
        report.populations.push_back(std::move(r));
      }
    });
    if (!units.contains(p.name)) keep_source(mapped, p, "fixed-point", f.spec);
  }

  // Synapse groups, each in its target's scale.
  std::vector<FixedGroup> groups;
  for (const ProjectionSpec& j : mapped.projections) {
    const WiringContext context{profile, o, fmt::format("{} -> {}", report_name(j.source), report_name(j.target)), dt,
                                units.at(j.target), mapped.population(j.source).size, mapped.population(j.target).size};
    const bool twinned = visit_twinned_wiring(j.wiring, [&]<class C>() {
      groups.push_back(WiringTwins<C>::fixed(j.wiring.connectivity<C>(), context));
      f.spec.add(ProjectionSpec{j.source, j.target, j.port, groups.back().wiring});
    });
    if (!twinned)
      fail_parameter("projection {} -> {}: its connectivity '{}' has no fixed-point twin", j.source, j.target,
                     j.wiring.name());
  }

  for (const FixedGroup& g : groups) {
    if (g.report.worst_case_step_input > report.accumulator_limit)
      report.notes.push_back(fmt::format("{}: if every source fired in one step the input ({} units) would wrap the "
                                         "{}-bit accumulator; it cannot wrap with fewer than {} of the largest weight "
                                         "arriving together", g.report.name, g.report.worst_case_step_input,
                                         profile.neurons.dendritic_accumulator_bits,
                                         report.accumulator_limit / g.largest_input + 1));
    if (g.report.clipped) report.notes.push_back(fmt::format("{}: {} weights clipped", g.report.name, g.report.clipped));
    report.groups.push_back(g.report);
  }
  return f;
}

// --- The fixed twin of the float compartment (twins.hpp).

FixedTwin<FixedCompartment::Parameters> Twins<FloatCompartment>::fixed(const Parameters& src, const PopulationSpec&,
                                                                       const FixedContext& c,
                                                                       PopulationQuantisation& r) {
  const auto& profile = c.profile;
  const auto accumulator_limit = (std::int64_t{1} << (profile.neurons.dendritic_accumulator_bits - 1)) - 1;
  const double weight_field = std::min<double>(double(accumulator_limit),
                                               kMantissaMagnitude * std::ldexp(1.0, fixed::kActivationShift + fixed::kWeightExponentMax));
  const bool pow2 = profile.neurons.v_min_power_of_two;
  const double max_threshold = *std::max_element(src.thresholds.begin(), src.thresholds.end());
  const double threshold_field = double(fixed::kThresholdMantissaMax) * (1 << fixed::kThresholdShift);
  const double bias_field = fixed::kBiasMantissaMax * std::ldexp(1.0, fixed::kBiasExponentMax);
  r.scale_per_mv = choose_scale({{"the largest threshold", safe_ratio(threshold_field, max_threshold)},
                                 {"v_min", safe_ratio(fixed::kStateMax, std::abs(src.v_min))},
                                 {"v_init", safe_ratio(fixed::kStateMax, std::abs(src.v_init))},
                                 {"the bias", safe_ratio(bias_field, std::abs(src.bias))},
                                 {"the largest weight", safe_ratio(weight_field, c.max_incoming_weight)}},
                                src.v_min, pow2, r.scale_reason);

  FixedTwin<FixedCompartment::Parameters> twin;
  auto& p = twin.parameters;
  quantise_decays(src.du, src.dv, p, r);
  quantise_bias(src.bias, r.scale_per_mv, p, r);
  quantise_floor(src.v_min, src.v_init, r.scale_per_mv, pow2, p, r);
  quantise_thresholds(src.thresholds, r.scale_per_mv, profile, c.options.thresholds, c.cores, p, r);
  p.refractory_steps = src.refractory_steps;
  p.holdoff_steps = src.holdoff_steps;
  p.accumulator_bits = int(profile.neurons.dendritic_accumulator_bits);
  if (src.holdoff_steps > 0 && !profile.neurons.programmable_neurons)
    fail_parameter("population '{}': a hold-off needs programmable neurons, profile '{}' has none", r.name, profile.name);
  if (src.refractory_steps > profile.neurons.max_refractory_steps)
    fail_parameter("population '{}': refractory hold of {} steps exceeds the profile's {}", r.name,
                   src.refractory_steps, profile.neurons.max_refractory_steps);
  twin.units_per_weight = r.scale_per_mv;
  return twin;
}

nlohmann::json GroupQuantisation::to_json() const {
  return nlohmann::json({{"name", name},
                           {"exponent", exponent},
                           {"weight_bits", weight_bits},
                           {"sign_mode", sign_mode},
                           {"unit", unit},
                           {"unit_mv_per_step", unit_mv_per_step},
                           {"max_abs_error_mv_per_step", max_abs_error_mv_per_step},
                           {"relative_rms_error", relative_rms_error},
                           {"step_floor_mv_per_step", step_floor_mv_per_step},
                           {"zeroed", zeroed},
                           {"clipped", clipped},
                           {"worst_case_step_input", worst_case_step_input}});
}

nlohmann::json QuantisationReport::to_json() const {
  using nlohmann::json;
  json populations_json = json::array(), groups_json = json::array();
  for (const auto& p : populations) {
    const auto& t = p.thresholds;
    populations_json.push_back(
        {{"name", p.name},
         {"scale_per_mv", p.scale_per_mv},
         {"scale_reason", p.scale_reason},
         {"du", p.du},
         {"dv", p.dv},
         {"du_relative_error", p.du_relative_error},
         {"dv_relative_error", p.dv_relative_error},
         {"bias_mantissa", p.bias_mantissa},
         {"bias_exponent", p.bias_exponent},
         {"bias_error_mv", p.bias_error_mv},
         {"v_min", p.v_min},
         {"v_min_mv", p.v_min_mv},
         {"thresholds",
          {{"distinct_float", t.distinct_float},
           {"distinct_fixed", t.distinct_fixed},
           {"max_distinct_per_core", t.max_distinct_per_core},
           {"configurations_per_core", t.configurations_per_core},
           {"representable", t.representable},
           {"fallback", t.fallback},
           {"max_abs_error_mv", t.max_abs_error_mv},
           {"mean_abs_error_mv", t.mean_abs_error_mv}}}});
  }
  for (const auto& g : groups) groups_json.push_back(g.to_json());
  const char* rounding = options.rounding == WeightRounding::Nearest ? "nearest"
                         : options.rounding == WeightRounding::Floor ? "floor" : "toward_zero";
  return {{"weight_bits", options.weight_bits},
          {"weight_rounding", rounding},
          {"threshold_policy", options.thresholds == ThresholdPolicy::Cluster ? "cluster" : "split_cores"},
          {"accumulator_limit", accumulator_limit},
          {"populations", populations_json},
          {"groups", groups_json},
          {"notes", notes}};
}

}  // namespace neuroshard::hw
