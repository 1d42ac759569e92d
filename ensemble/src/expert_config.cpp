#include "neuroshard/ensemble/expert_config.hpp"

#include <fmt/format.h>

#include "neuroshard/core/error.hpp"
#include "neuroshard/ensemble/stable_hash.hpp"

#include <algorithm>

namespace neuroshard::ensemble {

std::string_view to_string(ThetaAtTest value) {
  switch (value) {
    case ThetaAtTest::Learned: return "learned";
    case ThetaAtTest::Mean: return "mean";
    case ThetaAtTest::Uniform: return "uniform";
  }
  return "?";
}
std::string_view to_string(InputGain value) { return value == InputGain::None ? "none" : "calibrated"; }
std::string_view to_string(QueryMode value) { return value == QueryMode::Exact ? "exact" : "mean-drive"; }
std::string_view to_string(RestIntegration value) {
  return value == RestIntegration::Stepped ? "stepped" : "closed-form";
}
std::string_view to_string(TrainingRule value) {
  return value == TrainingRule::Unsupervised ? "unsupervised" : "place-labelled";
}
std::string_view to_string(WeightsAtTest value) {
  return value == WeightsAtTest::Learned ? "learned" : "standardised";
}
std::string_view to_string(InputCoding value) { return value == InputCoding::Intensity ? "intensity" : "on-off"; }
std::string_view to_string(InputDelays value) { return value == InputDelays::PerSynapse ? "per-synapse" : "per-source"; }

std::string ExpertConfig::describe_training() const {
  const auto& e = exc;
  const auto& i = inh;
  const auto& s = stdp;
  return fmt::format(
      "inputs={} excitatory={} dt_ms={} "
      "exc=[{} {} {} {} {} {} {} {} {} {} {} {} {} {} {} {} {}] "
      "inh=[{} {} {} {} {} {} {} {} {} {} {}] "
      "stdp=[{} {} {} {} {} {} {} {}] w_ei={} w_ie={} w0={} max_delay_ms={} "
      "stimulus_ms={} rest_ms={} initial_rest_ms={} intensity={} epochs={} assignment_epochs={} "
      "normalisation_total={}",
      inputs, excitatory, dt_ms, e.e_rest_mv, e.v_reset_mv, e.v_thresh_mv, e.theta_offset_mv, e.e_exc_mv, e.e_inh_mv,
      e.tau_m_ms, e.tau_ge_ms, e.tau_gi_ms, e.refractory_ms, e.v_init_mv, e.theta_init_mv, e.theta_plus_mv,
      e.tau_theta_ms, e.timer_rate, e.timer_threshold_ms, static_cast<int>(e.conductances), i.e_rest_mv, i.v_reset_mv,
      i.v_thresh_mv, i.e_exc_mv, i.e_inh_mv, i.tau_m_ms, i.tau_ge_ms, i.tau_gi_ms, i.refractory_ms, i.v_init_mv,
      static_cast<int>(i.conductances), s.tau_pre_ms, s.tau_post1_ms, s.tau_post2_ms, s.nu_pre, s.nu_post, s.w_min,
      s.w_max, static_cast<int>(s.pre_sign), w_exc_to_inh, w_inh_to_exc, initial_weight_scale, max_delay_ms,
      stimulus_ms, rest_ms, initial_rest_ms, intensity, epochs, assignment_epochs, normalisation_total) +
         // Only an input coding, a gain rule, per-source delays or closed-form rests are spelled out, so that hashes
         // of configurations without them are those written before the variants existed.
         (training_rule == TrainingRule::Unsupervised ? std::string()
                                                      : fmt::format(" training_rule={}", to_string(training_rule))) +
         (input_coding == InputCoding::Intensity ? std::string()
                                                 : fmt::format(" input_coding={}", to_string(input_coding))) +
         (input_delays == InputDelays::PerSynapse ? std::string()
                                                  : fmt::format(" input_delays={}", to_string(input_delays))) +
         (rest_integration == RestIntegration::Stepped
              ? std::string()
              : fmt::format(" rest_integration={}", to_string(rest_integration))) +
         (input_gain_rule == InputGain::None ? std::string() : fmt::format(" input_gain={}", to_string(input_gain_rule))) +
         (input_gain_power == 1.0 ? std::string() : fmt::format(" input_gain_power={}", input_gain_power)) +
         (input_gain_max == 0.0 ? std::string() : fmt::format(" input_gain_max={}", input_gain_max));
}

std::vector<float> input_rates(const PlaceImage& image, const ExpertConfig& config) {
  const std::size_t pixels = image.size();
  if (!config.input_gain.empty() && config.input_gain.size() != pixels)
    fail_parameter("input rates: {} input gains, expected one per pixel ({})", config.input_gain.size(), pixels);
  const auto gain = [&](std::size_t i) { return config.input_gain.empty() ? 1.f : config.input_gain[i]; };
  if (config.input_coding == InputCoding::Intensity) {
    std::vector<float> rates = rates_hz(image, config.intensity);
    for (std::size_t i = 0; i < config.input_gain.size(); ++i) rates[i] *= config.input_gain[i];
    return rates;
  }
  require_positive("input intensity", config.intensity);
  std::vector<float> rates(2 * pixels);
  for (std::size_t i = 0; i < pixels; ++i) {
    const double above = 2.0 * std::max(double(image[i]) - 127.5, 0.0), below = 2.0 * std::max(127.5 - double(image[i]), 0.0);
    rates[i] = static_cast<float>(above / config.intensity) * gain(i);
    rates[pixels + i] = static_cast<float>(below / config.intensity) * gain(i);
  }
  return rates;
}

std::string ExpertConfig::describe() const {
  std::string text = fmt::format("{} renormalise_after_training={} theta_at_test={}", describe_training(),
                                 renormalise_after_training, to_string(theta_at_test));
  if (theta_at_test == ThetaAtTest::Uniform) text += fmt::format(" theta_test_mv={}", theta_test_mv);
  if (weights_at_test != WeightsAtTest::Learned) text += fmt::format(" weights_at_test={}", to_string(weights_at_test));
  // Only a non-default query mode is spelled out, so that exact-mode hashes (stored with recorded
  // spike counts) are those of configurations written before the mode existed.
  if (query.mode != QueryMode::Exact)
    text += fmt::format(" query_mode={} query_dt_ms={} query_stimulus_ms={}", to_string(query.mode), query.dt_ms,
                        query.stimulus_ms);
  return text;
}


std::uint64_t ExpertConfig::training_hash() const { return stable_hash(describe_training()); }

std::uint64_t ExpertConfig::hash() const { return stable_hash(describe()); }

}  // namespace neuroshard::ensemble
