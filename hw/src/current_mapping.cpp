#include "neuroshard/hw/current_mapping.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>

#include "form_rewrite.hpp"
#include "neuroshard/hw/expert_network.hpp"
#include "neuroshard/hw/twins.hpp"
#include "neuroshard/models/integration.hpp"

namespace neuroshard::hw {

namespace {

// The smallest whole multiple of the reference step at which every delay fits the profile.
std::int32_t automatic_step_multiple(double longest_ms, double dt_ms, std::int64_t max_steps) {
  for (std::int32_t m = 1; m < 1000; ++m)
    if (whole_steps(longest_ms, m * dt_ms) <= max_steps) return m;
  fail_parameter("no hardware step up to 1000 x {} ms holds the longest delay ({} ms) in {} steps", dt_ms, longest_ms,
                 max_steps);
}

double longest_delay_ms(const NetworkSpec& spec) {
  double longest = 0;
  for (const auto& j : spec.projections) {
    if (j.wiring.is<models::Dense>()) {
      const Eigen::MatrixXf d = dense_delays_ms(j.wiring.connectivity<models::Dense>());
      if (d.size()) longest = std::max(longest, double(d.maxCoeff()));
    } else if (j.wiring.is<models::OneToOne>()) {
      longest = std::max(longest, j.wiring.connectivity<models::OneToOne>().delay_ms);
    } else if (j.wiring.is<models::AllToAllButSelf>()) {
      longest = std::max(longest, j.wiring.connectivity<models::AllToAllButSelf>().delay_ms);
    }
  }
  return longest;
}

// The mean, over the target's neurons, of their summed dense weights from sources into "ge".
double source_weight_sum(const NetworkSpec& spec, std::string_view target) {
  double sum = 0;
  for (const auto& j : spec.projections)
    if (j.target == target && j.port == "ge" && is_source(spec, j.source) && j.wiring.is<models::Dense>()) {
      const auto& w = j.wiring.connectivity<models::Dense>().weights;
      sum += double(w.sum()) / double(w.cols());
    }
  return sum;
}

double infinity() { return std::numeric_limits<double>::infinity(); }

void clip_refractory(PopulationMapping& p, const ResourceProfile& profile, MappingReport& r) {
  if (p.refractory_steps <= profile.neurons.max_refractory_steps) return;
  r.notes.push_back(fmt::format("a refractory hold of {} steps exceeds the profile's {}; clipped", p.refractory_steps,
                                profile.neurons.max_refractory_steps));
  p.refractory_steps = std::int32_t(profile.neurons.max_refractory_steps);
}

}  // namespace

CurrentForm map_to_current(const NetworkSpec& reference, const ResourceProfile& profile, const MappingOptions& o) {
  expert_network(reference);  // checks the shape the mapping's approximations assume, naming what is wrong
  CurrentForm form;
  MappingReport& r = form.report;
  const double reference_dt = reference.partition.dt_ms;
  r.reference_dt_ms = reference_dt;

  // Hardware step.
  std::int32_t m = 0;
  if (o.hw_dt_ms > 0) {
    const double ratio = o.hw_dt_ms / reference_dt;
    m = static_cast<std::int32_t>(std::llround(ratio));
    if (m < 1 || std::abs(ratio - m) > 1e-9)
      fail_parameter("hw_dt_ms = {} must be a whole multiple of the expert's dt_ms = {}", o.hw_dt_ms, reference_dt);
    r.time_step_reason = "chosen by the caller";
  } else {
    m = automatic_step_multiple(longest_delay_ms(reference), reference_dt, profile.neurons.max_axon_delay_steps);
    r.time_step_reason = m == 1 ? "the reference step: every delay fits the axon delays"
                                : fmt::format("{} reference steps: the smallest multiple at which every delay fits {} "
                                              "axon-delay steps", m, profile.neurons.max_axon_delay_steps);
  }
  const double dt = m * reference_dt;
  r.hw_dt_ms = dt;
  r.mean_input_rate_hz = o.mean_input_rate_hz.value_or(127.5 / 4.0);
  require_non_negative("mean_input_rate_hz", r.mean_input_rate_hz);

  // Populations, model by model; a port conversion per twinned population.
  form.spec = empty_form(reference, dt);
  std::map<std::string, std::vector<PortTwin>, std::less<>> ports;
  for (const PopulationSpec& p : reference.populations) {
    const CurrentContext context{profile, o, reference_dt, m, dt, r.mean_input_rate_hz,
                                 source_weight_sum(reference, p.name)};
    const bool twinned = visit_twinned_model(p.model, [&]<class M>() {
      if constexpr (requires { typename Twins<M>::Current; }) {
        auto twin = Twins<M>::current(p.model.parameters<M>(), p, context, r);
        form.spec.add(PopulationSpec{p.name, p.size, ModelSpec::of<typename Twins<M>::Current>(twin.parameters)});
        ports[p.name] = std::move(twin.ports);
      }
    });
    if (!twinned || !ports.contains(p.name)) keep_source(reference, p, "float-current", form.spec);
  }

  // Projections, wiring by wiring, into the twins' ports.
  const CurrentContext context{profile, o, reference_dt, m, dt, r.mean_input_rate_hz, 0};
  for (const ProjectionSpec& j : reference.projections) {
    const auto target = ports.find(j.target);
    const PortTwin* port = nullptr;
    if (target != ports.end())
      for (const auto& candidate : target->second)
        if (candidate.port == j.port) port = &candidate;
    if (!port)
      fail_parameter("projection {} -> {}: the float-current twin of '{}' has no counterpart of port '{}'", j.source,
                     j.target, j.target, j.port);
    const Wiring wiring = j.wiring.without_rule();  // every form is static
    const bool twinned = visit_twinned_wiring(wiring, [&]<class C>() {
      form.spec.add(ProjectionSpec{j.source, j.target, port->twin_port,
                                   Wiring::of(WiringTwins<C>::current(wiring.connectivity<C>(), *port, context, r))});
    });
    if (!twinned)
      fail_parameter("projection {} -> {}: its connectivity '{}' has no float-current twin", j.source, j.target,
                     wiring.name());
  }

  if (r.delays_clipped)
    r.notes.push_back(fmt::format("{} delays exceed {} steps at {} ms and were clipped", r.delays_clipped,
                                  profile.neurons.max_axon_delay_steps, dt));
  for (const PopulationSpec& p : form.spec.populations) {
    if (!p.model.is<FloatCompartment>()) continue;
    const auto& thresholds = p.model.parameters<FloatCompartment>().thresholds;
    if (std::any_of(thresholds.begin(), thresholds.end(), [](double t) { return t < 0; }))
      r.notes.push_back(fmt::format("some {} thresholds lie below the reset potential: those neurons fire after every "
                                    "hold", report_name(p.name)));
  }
  return form;
}

// --- The float-current twins (twins.hpp).

CurrentTwin<FloatCompartment::Parameters> Twins<models::LifCondAdaptive>::current(const Parameters& ex,
                                                                                  const PopulationSpec& population,
                                                                                  const CurrentContext& c,
                                                                                  MappingReport& r) {
  const auto& o = c.options;
  const auto& profile = c.profile;
  const double reference_dt = c.reference_dt_ms, dt = c.hw_dt_ms;
  // Per-step retentions of the reference, compounded over one hardware step.
  const auto over_step = [&](double per_reference_step) { return std::pow(per_reference_step, c.step_multiple); };
  const double f_ge = models::decay_factor(ex.conductances, ex.tau_ge_ms, reference_dt, "excitatory tau_ge_ms");
  const double f_gi = models::decay_factor(ex.conductances, ex.tau_gi_ms, reference_dt, "excitatory tau_gi_ms");
  const double F_ge = over_step(f_ge);

  std::vector<double> theta;
  if (const auto* values = population.find_values("theta"))
    theta = values->values;
  else
    theta.assign(population.size, double(static_cast<float>(ex.theta_init_mv)));
  double mean_theta = 0;
  for (double t : theta) mean_theta += t;
  mean_theta /= double(theta.size());
  const double base_threshold = ex.v_thresh_mv - ex.theta_offset_mv;
  PopulationMapping& pe = r.excitatory;
  pe.v_ref_mv = o.v_ref_excitatory_mv.value_or(0.5 * (ex.e_rest_mv + base_threshold + mean_theta));
  pe.excitatory_drive_mv = ex.e_exc_mv - pe.v_ref_mv;
  pe.inhibitory_drive_mv = ex.e_inh_mv - pe.v_ref_mv;
  pe.v_min_mv = o.reversal_floor ? ex.e_inh_mv - ex.v_reset_mv : -infinity();
  pe.v_init_mv = std::max(ex.v_init_mv - ex.v_reset_mv, pe.v_min_mv);
  pe.refractory_steps = std::max<std::int32_t>(0, whole_steps(ex.refractory_ms, dt) - 1);
  const std::int32_t timer_steps =
      static_cast<std::int32_t>(std::floor(ex.timer_threshold_ms / (ex.timer_rate * dt) + 1e-9));

  TimerPolicy timer = o.timer;
  if (timer == TimerPolicy::Automatic)
    timer = profile.neurons.programmable_neurons ? TimerPolicy::HoldOff : TimerPolicy::Refractory;
  switch (timer) {
    case TimerPolicy::HoldOff:
      if (!profile.neurons.programmable_neurons)
        fail_parameter("profile '{}' has no programmable neurons: the timer cannot be a hold-off (use the refractory "
                       "or drop policy)", profile.name);
      pe.holdoff_steps = timer_steps;
      r.timer = fmt::format("hold-off: a spike needs more than {} steps ({:.4g} ms) since the last one", timer_steps,
                            timer_steps * dt);
      break;
    case TimerPolicy::Refractory: {
      const std::int32_t stretched = std::min<std::int64_t>(profile.neurons.max_refractory_steps,
                                                            std::max(pe.refractory_steps, timer_steps));
      // The profile's limit may hold v for less than even the reference's own refractory period.
      const char* change = stretched > pe.refractory_steps   ? "stretched"
                           : stretched < pe.refractory_steps ? "shortened, to the profile's limit,"
                                                             : "kept";
      r.timer = fmt::format("approximated: refractory hold {} from {} to {} steps ({:.4g} ms; the timer asks for a "
                            "{:.4g} ms minimum interval)", change, pe.refractory_steps, stretched, stretched * dt,
                            timer_steps * dt);
      pe.refractory_steps = stretched;
      break;
    }
    case TimerPolicy::Drop:
      r.timer = "dropped";
      break;
    case TimerPolicy::Automatic:
      break;
  }
  clip_refractory(pe, profile, r);

  // Mean-conductance leak: mean g = rate x dt x (mean weight sum) / (1 - f_ge).
  pe.mean_conductance = c.mean_input_rate_hz * 1e-3 * reference_dt * c.source_weight_sum / (1.0 - f_ge);
  const double f_leak = 1.0 - reference_dt / ex.tau_m_ms * (1.0 + pe.mean_conductance);
  if (!(f_leak > 0))
    fail_parameter("population '{}': a mean input conductance of {} makes the membrane step unstable at dt = {} ms",
                   population.name, pe.mean_conductance, reference_dt);
  const double F_leak = over_step(f_leak);
  pe.resting_mv = (ex.e_rest_mv - ex.v_reset_mv + pe.mean_conductance * (pe.v_ref_mv - ex.v_reset_mv)) /
                  (1.0 + pe.mean_conductance);

  CurrentTwin<FloatCompartment::Parameters> twin;
  auto& ce = twin.parameters;
  ce.du = 1.0 - F_ge;
  ce.dv = 1.0 - F_leak;
  ce.bias = pe.resting_mv * (1.0 - F_leak);
  ce.thresholds.clear();
  for (double t : theta) ce.thresholds.push_back(base_threshold + t - ex.v_reset_mv);
  ce.refractory_steps = pe.refractory_steps;
  ce.holdoff_steps = pe.holdoff_steps;
  ce.v_min = pe.v_min_mv;
  ce.v_init = pe.v_init_mv;

  // Weights: a conductance jump -> the current jump that delivers the same charge to v; one
  // synaptic current, so inhibition (tau_gi) is rescaled onto the excitatory current's decay.
  const double rate = reference_dt / ex.tau_m_ms;
  const double input_scale = rate * pe.excitatory_drive_mv * (1.0 - F_ge) / (1.0 - f_ge);
  r.inhibition_charge_factor = (1.0 - F_ge) / (1.0 - f_gi);
  const double inhibitory_drive = pe.inhibitory_drive_mv, charge = r.inhibition_charge_factor;
  twin.ports = {{"ge", "a_in", [input_scale](double w) { return w * input_scale; }},
                {"gi", "a_in", [rate, inhibitory_drive, charge](double w) { return w * rate * inhibitory_drive * charge; }}};
  return twin;
}

CurrentTwin<FloatCompartment::Parameters> Twins<models::LifCond>::current(const Parameters& in, const PopulationSpec&,
                                                                          const CurrentContext& c, MappingReport& r) {
  const auto& o = c.options;
  const double reference_dt = c.reference_dt_ms, dt = c.hw_dt_ms;
  const auto over_step = [&](double per_reference_step) { return std::pow(per_reference_step, c.step_multiple); };
  const double f_ge = models::decay_factor(in.conductances, in.tau_ge_ms, reference_dt, "inhibitory tau_ge_ms");
  const double f_gi = models::decay_factor(in.conductances, in.tau_gi_ms, reference_dt, "inhibitory tau_gi_ms");
  const double f_m = 1.0 - reference_dt / in.tau_m_ms;
  const double F_ge = over_step(f_ge), F_m = over_step(f_m);

  PopulationMapping& pi = r.inhibitory;
  pi.v_ref_mv = o.v_ref_inhibitory_mv.value_or(0.5 * (in.e_rest_mv + in.v_thresh_mv));
  pi.excitatory_drive_mv = in.e_exc_mv - pi.v_ref_mv;
  pi.inhibitory_drive_mv = in.e_inh_mv - pi.v_ref_mv;
  pi.v_min_mv = o.reversal_floor ? in.e_inh_mv - in.v_reset_mv : -infinity();
  pi.v_init_mv = std::max(in.v_init_mv - in.v_reset_mv, pi.v_min_mv);
  pi.refractory_steps = std::max<std::int32_t>(0, whole_steps(in.refractory_ms, dt) - 1);
  clip_refractory(pi, c.profile, r);
  // Its input is the excitatory neurons' sparse spikes, not the sources' rates: no mean-conductance leak.
  pi.resting_mv = in.e_rest_mv - in.v_reset_mv;

  CurrentTwin<FloatCompartment::Parameters> twin;
  auto& ci = twin.parameters;
  ci.du = 1.0 - F_ge;
  ci.dv = 1.0 - F_m;
  ci.bias = pi.resting_mv * (1.0 - F_m);
  ci.thresholds = {in.v_thresh_mv - in.v_reset_mv};
  ci.refractory_steps = pi.refractory_steps;
  ci.v_min = pi.v_min_mv;
  ci.v_init = pi.v_init_mv;

  const double rate = reference_dt / in.tau_m_ms;
  const double excitatory_drive = pi.excitatory_drive_mv, inhibitory_drive = pi.inhibitory_drive_mv;
  const double kept = 1.0 - F_ge, lost = 1.0 - f_ge, lost_gi = 1.0 - f_gi;
  twin.ports = {{"ge", "a_in",
                 [rate, excitatory_drive, kept, lost](double w) { return w * rate * excitatory_drive * kept / lost; }},
                {"gi", "a_in", [rate, inhibitory_drive, kept, lost_gi](double w) {
                   return w * rate * inhibitory_drive * kept / lost_gi;
                 }}};
  return twin;
}

namespace {

// Delays at the hardware step, clipped to the profile's axon delays.
std::int32_t hardware_delay(double delay_ms, const CurrentContext& c, MappingReport& r) {
  std::int32_t d = whole_steps(delay_ms, c.hw_dt_ms);
  if (d > c.profile.neurons.max_axon_delay_steps) {
    d = std::int32_t(c.profile.neurons.max_axon_delay_steps);
    ++r.delays_clipped;
  }
  r.max_delay_steps = std::max(r.max_delay_steps, d);
  return d;
}

}  // namespace

models::Dense WiringTwins<models::Dense>::current(const models::Dense& dense, const PortTwin& port,
                                                  const CurrentContext& c, MappingReport& r) {
  const Eigen::MatrixXf delays_ms = dense_delays_ms(dense);
  IntMatrix steps(delays_ms.rows(), delays_ms.cols());
  for (Eigen::Index i = 0; i < delays_ms.rows(); ++i)
    for (Eigen::Index j = 0; j < delays_ms.cols(); ++j) steps(i, j) = hardware_delay(delays_ms(i, j), c, r);
  models::Dense twin;
  twin.weights = dense.weights.cast<double>().unaryExpr([&](double w) { return port.weight(w); }).cast<float>();
  twin.delays_ms = steps.cast<float>() * float(c.hw_dt_ms);
  return twin;
}

models::OneToOne WiringTwins<models::OneToOne>::current(const models::OneToOne& one, const PortTwin& port,
                                                        const CurrentContext& c, MappingReport& r) {
  return {float(port.weight(one.weight)), hardware_delay(one.delay_ms, c, r) * c.hw_dt_ms};
}

models::AllToAllButSelf WiringTwins<models::AllToAllButSelf>::current(const models::AllToAllButSelf& all,
                                                                      const PortTwin& port, const CurrentContext& c,
                                                                      MappingReport& r) {
  return {float(port.weight(all.weight)), hardware_delay(all.delay_ms, c, r) * c.hw_dt_ms};
}

nlohmann::json MappingReport::to_json() const {
  const auto population = [](const PopulationMapping& p) {
    return nlohmann::json{{"v_ref_mv", p.v_ref_mv},
                          {"mean_conductance", p.mean_conductance},
                          {"resting_mv", p.resting_mv},
                          {"excitatory_drive_mv", p.excitatory_drive_mv},
                          {"inhibitory_drive_mv", p.inhibitory_drive_mv},
                          {"v_min_mv", std::isfinite(p.v_min_mv) ? nlohmann::json(p.v_min_mv) : nlohmann::json(nullptr)},
                          {"v_init_mv", p.v_init_mv},
                          {"refractory_steps", p.refractory_steps},
                          {"holdoff_steps", p.holdoff_steps}};
  };
  return {{"reference_dt_ms", reference_dt_ms},
          {"hw_dt_ms", hw_dt_ms},
          {"time_step_reason", time_step_reason},
          {"mean_input_rate_hz", mean_input_rate_hz},
          {"excitatory", population(excitatory)},
          {"inhibitory", population(inhibitory)},
          {"inhibition_charge_factor", inhibition_charge_factor},
          {"timer", timer},
          {"max_delay_steps", max_delay_steps},
          {"delays_clipped", delays_clipped},
          {"notes", notes}};
}

}  // namespace neuroshard::hw
