#include "neuroshard/hw/current_mapping.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "neuroshard/models/integration.hpp"

namespace neuroshard::hw {

namespace {

std::int32_t delay_steps(double delay_ms, double dt_ms) { return static_cast<std::int32_t>(std::llround(delay_ms / dt_ms)); }

// The smallest whole multiple of the reference step at which every delay fits the profile.
std::int32_t automatic_step_multiple(const ExpertNetwork& e, std::int64_t max_steps) {
  const float* d = e.input_delays_ms.data();
  const double longest = e.input_delays_ms.size() ? double(*std::max_element(d, d + e.input_delays_ms.size())) : 0.0;
  for (std::int32_t m = 1; m < 1000; ++m)
    if (delay_steps(longest, m * e.dt_ms) <= max_steps) return m;
  fail_parameter("expert '{}': no hardware step up to 1000 x {} ms holds the longest delay ({} ms) in {} steps", e.name,
                 e.dt_ms, longest, max_steps);
}

double infinity() { return std::numeric_limits<double>::infinity(); }

}  // namespace

CurrentExpert map_to_current(const ExpertNetwork& e, const ResourceProfile& profile, const MappingOptions& o) {
  e.validate();
  const auto& ex = e.excitatory;
  const auto& in = e.inhibitory;
  CurrentExpert c;
  c.name = e.name;
  MappingReport& r = c.report;
  r.reference_dt_ms = e.dt_ms;

  // Hardware step.
  std::int32_t m = 0;
  if (o.hw_dt_ms > 0) {
    const double ratio = o.hw_dt_ms / e.dt_ms;
    m = static_cast<std::int32_t>(std::llround(ratio));
    if (m < 1 || std::abs(ratio - m) > 1e-9)
      fail_parameter("hw_dt_ms = {} must be a whole multiple of the expert's dt_ms = {}", o.hw_dt_ms, e.dt_ms);
    r.time_step_reason = "chosen by the caller";
  } else {
    m = automatic_step_multiple(e, profile.neurons.max_axon_delay_steps);
    r.time_step_reason = m == 1 ? "the reference step: every delay fits the axon delays"
                                : fmt::format("{} reference steps: the smallest multiple at which every delay fits {} "
                                              "axon-delay steps", m, profile.neurons.max_axon_delay_steps);
  }
  const double dt = m * e.dt_ms;
  c.dt_ms = r.hw_dt_ms = dt;

  // Per-step retentions of the reference, compounded over one hardware step.
  const auto over_step = [&](double per_reference_step) { return std::pow(per_reference_step, m); };
  const double f_ge = models::decay_factor(ex.conductances, ex.tau_ge_ms, e.dt_ms, "excitatory tau_ge_ms");
  const double f_gi = models::decay_factor(ex.conductances, ex.tau_gi_ms, e.dt_ms, "excitatory tau_gi_ms");
  const double f_ge_inh = models::decay_factor(in.conductances, in.tau_ge_ms, e.dt_ms, "inhibitory tau_ge_ms");
  const double f_m_inh = 1.0 - e.dt_ms / in.tau_m_ms;
  const double F_ge = over_step(f_ge), F_ge_inh = over_step(f_ge_inh), F_m_inh = over_step(f_m_inh);

  // Excitatory population.
  double mean_theta = 0;
  for (float t : e.theta_mv) mean_theta += t;
  mean_theta /= double(e.theta_mv.size());
  const double base_threshold = ex.v_thresh_mv - ex.theta_offset_mv;
  PopulationMapping& pe = r.excitatory;
  pe.v_ref_mv = o.v_ref_excitatory_mv.value_or(0.5 * (ex.e_rest_mv + base_threshold + mean_theta));
  pe.excitatory_drive_mv = ex.e_exc_mv - pe.v_ref_mv;
  pe.inhibitory_drive_mv = ex.e_inh_mv - pe.v_ref_mv;
  pe.v_min_mv = o.reversal_floor ? ex.e_inh_mv - ex.v_reset_mv : -infinity();
  pe.v_init_mv = std::max(ex.v_init_mv - ex.v_reset_mv, pe.v_min_mv);
  pe.refractory_steps = std::max<std::int32_t>(0, delay_steps(ex.refractory_ms, dt) - 1);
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

  // Inhibitory population.
  PopulationMapping& pi = r.inhibitory;
  pi.v_ref_mv = o.v_ref_inhibitory_mv.value_or(0.5 * (in.e_rest_mv + in.v_thresh_mv));
  pi.excitatory_drive_mv = in.e_exc_mv - pi.v_ref_mv;
  pi.inhibitory_drive_mv = in.e_inh_mv - pi.v_ref_mv;
  pi.v_min_mv = o.reversal_floor ? in.e_inh_mv - in.v_reset_mv : -infinity();
  pi.v_init_mv = std::max(in.v_init_mv - in.v_reset_mv, pi.v_min_mv);
  pi.refractory_steps = std::max<std::int32_t>(0, delay_steps(in.refractory_ms, dt) - 1);

  for (PopulationMapping* p : {&pe, &pi})
    if (p->refractory_steps > profile.neurons.max_refractory_steps) {
      r.notes.push_back(fmt::format("a refractory hold of {} steps exceeds the profile's {}; clipped",
                                    p->refractory_steps, profile.neurons.max_refractory_steps));
      p->refractory_steps = std::int32_t(profile.neurons.max_refractory_steps);
    }

  // Mean-conductance leak of the excitatory neurons: mean g = rate x dt x (mean weight sum) / (1 - f_ge).
  r.mean_input_rate_hz = o.mean_input_rate_hz.value_or(127.5 / 4.0);
  require_non_negative("mean_input_rate_hz", r.mean_input_rate_hz);
  const double weight_sum = double(e.input_weights.sum()) / double(e.excitatory_size());
  pe.mean_conductance = r.mean_input_rate_hz * 1e-3 * e.dt_ms * weight_sum / (1.0 - f_ge);
  const double f_leak = 1.0 - e.dt_ms / ex.tau_m_ms * (1.0 + pe.mean_conductance);
  if (!(f_leak > 0))
    fail_parameter("expert '{}': a mean input conductance of {} makes the membrane step unstable at dt = {} ms",
                   e.name, pe.mean_conductance, e.dt_ms);
  const double F_leak = over_step(f_leak);
  pe.resting_mv = (ex.e_rest_mv - ex.v_reset_mv + pe.mean_conductance * (pe.v_ref_mv - ex.v_reset_mv)) /
                  (1.0 + pe.mean_conductance);
  pi.resting_mv = in.e_rest_mv - in.v_reset_mv;

  auto& ce = c.excitatory;
  ce.du = 1.0 - F_ge;
  ce.dv = 1.0 - F_leak;
  ce.bias = pe.resting_mv * (1.0 - F_leak);
  ce.thresholds.clear();
  for (float theta : e.theta_mv) ce.thresholds.push_back(base_threshold + theta - ex.v_reset_mv);
  ce.refractory_steps = pe.refractory_steps;
  ce.holdoff_steps = pe.holdoff_steps;
  ce.v_min = pe.v_min_mv;
  ce.v_init = pe.v_init_mv;

  auto& ci = c.inhibitory;
  ci.du = 1.0 - F_ge_inh;
  ci.dv = 1.0 - F_m_inh;
  ci.bias = pi.resting_mv * (1.0 - F_m_inh);
  ci.thresholds = {in.v_thresh_mv - in.v_reset_mv};
  ci.refractory_steps = pi.refractory_steps;
  ci.v_min = pi.v_min_mv;
  ci.v_init = pi.v_init_mv;

  // Weights: a conductance jump -> the current jump that delivers the same charge to v.
  const double input_scale = (e.dt_ms / ex.tau_m_ms) * pe.excitatory_drive_mv * (1.0 - F_ge) / (1.0 - f_ge);
  r.inhibition_charge_factor = (1.0 - F_ge) / (1.0 - f_gi);
  c.input_weights = (e.input_weights.cast<double>() * input_scale).cast<float>();
  c.inhibitory_to_excitatory =
      float(e.inhibitory_to_excitatory * (e.dt_ms / ex.tau_m_ms) * pe.inhibitory_drive_mv * r.inhibition_charge_factor);
  c.excitatory_to_inhibitory =
      float(e.excitatory_to_inhibitory * (e.dt_ms / in.tau_m_ms) * pi.excitatory_drive_mv * (1.0 - F_ge_inh) / (1.0 - f_ge_inh));

  // Delays at the hardware step.
  c.input_delay_steps.resize(e.input_delays_ms.rows(), e.input_delays_ms.cols());
  for (Eigen::Index i = 0; i < e.input_delays_ms.rows(); ++i)
    for (Eigen::Index j = 0; j < e.input_delays_ms.cols(); ++j) {
      std::int32_t d = delay_steps(e.input_delays_ms(i, j), dt);
      if (d > profile.neurons.max_axon_delay_steps) {
        d = std::int32_t(profile.neurons.max_axon_delay_steps);
        ++r.delays_clipped;
      }
      c.input_delay_steps(i, j) = d;
      r.max_delay_steps = std::max(r.max_delay_steps, d);
    }
  if (r.delays_clipped)
    r.notes.push_back(fmt::format("{} delays exceed {} steps at {} ms and were clipped", r.delays_clipped,
                                  profile.neurons.max_axon_delay_steps, dt));
  if (std::any_of(ce.thresholds.begin(), ce.thresholds.end(), [](double t) { return t < 0; }))
    r.notes.push_back("some excitatory thresholds lie below the reset potential: those neurons fire after every hold");
  return c;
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
