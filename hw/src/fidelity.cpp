#include "neuroshard/hw/fidelity.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <nlohmann/json.hpp>

#include "neuroshard/core/error.hpp"

namespace neuroshard::hw {

namespace {

// Empty where either vector is constant: r has no value there (0 / 0).
std::optional<double> pearson(std::span<const double> x, std::span<const double> y) {
  const double n = double(x.size());
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) mx += x[i], my += y[i];
  mx /= n;
  my /= n;
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (sxx == 0 || syy == 0) return std::nullopt;
  return sxy / std::sqrt(sxx * syy);
}

// The index of the largest value (ties: the lowest), or none where every value is zero.
template <class Values>
std::optional<std::size_t> winner(const Values& values) {
  const auto best = std::max_element(values.begin(), values.end());
  if (best == values.end() || *best <= 0) return std::nullopt;
  return std::size_t(best - values.begin());
}

// Mean count of the neurons of each label.
std::vector<double> label_scores(const std::vector<std::uint32_t>& counts, std::span<const std::int32_t> labels) {
  const auto n = std::size_t(*std::max_element(labels.begin(), labels.end())) + 1;
  std::vector<double> sum(n, 0.0), members(n, 0.0);
  for (std::size_t i = 0; i < counts.size(); ++i) {
    sum[std::size_t(labels[i])] += counts[i];
    members[std::size_t(labels[i])] += 1;
  }
  for (std::size_t l = 0; l < n; ++l) sum[l] = members[l] > 0 ? sum[l] / members[l] : 0.0;
  return sum;
}

std::optional<double> fraction(std::size_t part, std::size_t whole) {
  if (whole == 0) return std::nullopt;
  return double(part) / double(whole);
}

}  // namespace

CountComparison compare_counts(std::string reference, const std::vector<std::vector<std::uint32_t>>& a,
                               std::string candidate, const std::vector<std::vector<std::uint32_t>>& b,
                               std::span<const std::int32_t> labels) {
  if (a.size() != b.size() || a.empty())
    fail_parameter("compare_counts: {} has {} presentations and {} has {}; expected the same, at least one", reference,
                   a.size(), candidate, b.size());
  CountComparison c;
  c.reference = std::move(reference);
  c.candidate = std::move(candidate);
  c.presentations = a.size();
  std::vector<double> all_a, all_b, scores_a, scores_b;
  std::size_t agree = 0, best_agree = 0, correlated = 0;
  double correlation_sum = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (a[k].size() != b[k].size()) fail_parameter("compare_counts: presentation {} has different neuron counts", k);
    const auto wa = winner(a[k]), wb = winner(b[k]);
    const bool silent = !wa && !wb;
    c.silent_presentations += silent ? 1 : 0;
    if (!labels.empty()) {
      if (labels.size() != a[k].size())
        fail_parameter("compare_counts: {} labels for {} neurons; expected one per neuron", labels.size(), a[k].size());
      const auto sa = label_scores(a[k], labels), sb = label_scores(b[k], labels);
      const auto la = winner(sa);
      best_agree += !silent && la && la == winner(sb) ? 1 : 0;
      scores_a.insert(scores_a.end(), sa.begin(), sa.end());
      scores_b.insert(scores_b.end(), sb.begin(), sb.end());
    }
    std::vector<double> xa(a[k].begin(), a[k].end()), xb(b[k].begin(), b[k].end());
    if (const auto r = pearson(xa, xb)) {
      correlation_sum += *r;
      ++correlated;
    }
    all_a.insert(all_a.end(), xa.begin(), xa.end());
    all_b.insert(all_b.end(), xb.begin(), xb.end());
    agree += !silent && wa == wb ? 1 : 0;
    for (auto v : a[k]) c.reference_spikes += v;
    for (auto v : b[k]) c.candidate_spikes += v;
  }
  c.correlation = pearson(all_a, all_b);
  c.uncorrelated_presentations = a.size() - correlated;
  if (correlated > 0) c.mean_presentation_correlation = correlation_sum / double(correlated);
  c.winner_agreement = fraction(agree, a.size() - c.silent_presentations);
  if (!labels.empty()) {
    c.score_correlation = pearson(scores_a, scores_b);
    c.best_label_agreement = fraction(best_agree, a.size() - c.silent_presentations);
  }
  return c;
}

FidelityReport measure_fidelity(const ExpertForms& expert, std::span<const std::vector<float>> rates,
                                const PresentationSchedule& schedule, std::uint64_t seed,
                                std::span<const std::int32_t> labels) {
  const double dt = expert.dt_ms(Backend::FloatConductance);
  const auto spikes = poisson_presentations(rates, schedule, dt, seed);
  const auto other_draw = poisson_presentations(rates, schedule, dt, seed + 1);
  const auto run = [&](Backend backend, const auto& input) {
    return run_presentations(expert.spec(backend), input, rates.size(), schedule);
  };
  const auto conductance = run(Backend::FloatConductance, spikes);
  const auto again = run(Backend::FloatConductance, other_draw);
  const auto current = run(Backend::FloatCurrent, spikes);
  const auto current_again = run(Backend::FloatCurrent, other_draw);
  const auto fixed = run(Backend::FixedCurrent, spikes);
  const auto& c = conductance.excitatory_counts;
  FidelityReport r;
  r.presentations = rates.size();
  r.mapping = compare_counts("float_conductance", c, "float_current", current.excitatory_counts, labels);
  r.quantisation = compare_counts("float_current", current.excitatory_counts, "fixed_current", fixed.excitatory_counts, labels);
  r.end_to_end = compare_counts("float_conductance", c, "fixed_current", fixed.excitatory_counts, labels);
  r.noise_floor = compare_counts("float_conductance", c, "float_conductance'", again.excitatory_counts, labels);
  r.current_noise_floor = compare_counts("float_current", current.excitatory_counts, "float_current'",
                                         current_again.excitatory_counts, labels);
  if (expert.fixed_conductance) {
    const auto fixed_conductance = run(Backend::FixedConductance, spikes);
    r.conductance_quantisation = compare_counts("float_conductance", c, "fixed_conductance",
                                                fixed_conductance.excitatory_counts, labels);
  }
  return r;
}

namespace {

nlohmann::json or_null(const std::optional<double>& value) { return value ? nlohmann::json(*value) : nlohmann::json(); }

std::string cell(const std::optional<double>& value, int width, int precision) {
  return value ? fmt::format("{:>{}.{}f}", *value, width, precision) : fmt::format("{:>{}}", "n/a", width);
}

}  // namespace

nlohmann::json CountComparison::to_json() const {
  return {{"reference", reference},
          {"candidate", candidate},
          {"presentations", presentations},
          {"correlation", or_null(correlation)},
          {"mean_presentation_correlation", or_null(mean_presentation_correlation)},
          {"uncorrelated_presentations", uncorrelated_presentations},
          {"silent_presentations", silent_presentations},
          {"winner_agreement", or_null(winner_agreement)},
          {"score_correlation", or_null(score_correlation)},
          {"best_label_agreement", or_null(best_label_agreement)},
          {"reference_spikes", reference_spikes},
          {"candidate_spikes", candidate_spikes}};
}

nlohmann::json FidelityReport::to_json() const {
  return {{"presentations", presentations},
          {"mapping", mapping.to_json()},
          {"quantisation", quantisation.to_json()},
          {"end_to_end", end_to_end.to_json()},
          {"noise_floor", noise_floor.to_json()},
          {"current_noise_floor", current_noise_floor.to_json()},
          {"conductance_quantisation", conductance_quantisation ? conductance_quantisation->to_json() : nlohmann::json()}};
}

std::string FidelityReport::to_table() const {
  std::string out = fmt::format("{:<13} {:<18} {:<19} {:>7} {:>7} {:>7} {:>7} {:>7} {:>8} {:>8}\n", "effect",
                                "reference", "candidate", "corr", "p-corr", "winner", "score r", "best", "ref spk",
                                "cand spk");
  std::vector<std::pair<const char*, const CountComparison*>> rows{{"mapping", &mapping},
                                                                   {"quantisation", &quantisation},
                                                                   {"end to end", &end_to_end},
                                                                   {"noise floor", &noise_floor},
                                                                   {"noise floor", &current_noise_floor}};
  if (conductance_quantisation) rows.push_back({"quantisation", &*conductance_quantisation});
  std::string notes;
  for (const auto& [name, c] : rows) {
    out += fmt::format("{:<13} {:<18} {:<19} {} {} {} {} {} {:>8} {:>8}\n", name, c->reference, c->candidate,
                       cell(c->correlation, 7, 4), cell(c->mean_presentation_correlation, 7, 4),
                       cell(c->winner_agreement, 7, 2), cell(c->score_correlation, 7, 4),
                       cell(c->best_label_agreement, 7, 2), c->reference_spikes, c->candidate_spikes);
    if (c->uncorrelated_presentations > 0 || c->silent_presentations > 0)
      notes += fmt::format("{} {} -> {}: {} of {} presentations without a correlation (one side's counts all "
                           "equal), left out of p-corr; {} silent on both sides, left out of winner and best\n",
                           name, c->reference, c->candidate, c->uncorrelated_presentations, c->presentations,
                           c->silent_presentations);
  }
  return out + notes;
}

}  // namespace neuroshard::hw
