#include "neuroshard/hw/fidelity.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "neuroshard/core/error.hpp"

namespace neuroshard::hw {

namespace {

double pearson(std::span<const double> x, std::span<const double> y) {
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
  if (sxx == 0 && syy == 0) return 1.0;  // both constant: identical up to the count level
  if (sxx == 0 || syy == 0) return 0.0;
  return sxy / std::sqrt(sxx * syy);
}

template <class Counts>
std::size_t winner(const Counts& counts) {
  return std::size_t(std::max_element(counts.begin(), counts.end()) - counts.begin());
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

}  // namespace

CountComparison compare_counts(std::string reference, const std::vector<std::vector<std::uint32_t>>& a,
                               std::string candidate, const std::vector<std::vector<std::uint32_t>>& b,
                               std::span<const std::int32_t> labels) {
  if (a.size() != b.size() || a.empty())
    fail_parameter("compare_counts: {} has {} presentations and {} has {}; expected the same, at least one", reference,
                   a.size(), candidate, b.size());
  CountComparison c{std::move(reference), std::move(candidate)};
  std::vector<double> all_a, all_b, scores_a, scores_b;
  std::size_t agree = 0, best_agree = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (a[k].size() != b[k].size()) fail_parameter("compare_counts: presentation {} has different neuron counts", k);
    if (!labels.empty()) {
      if (labels.size() != a[k].size())
        fail_parameter("compare_counts: {} labels for {} neurons; expected one per neuron", labels.size(), a[k].size());
      const auto sa = label_scores(a[k], labels), sb = label_scores(b[k], labels);
      best_agree += winner(sa) == winner(sb) ? 1 : 0;
      scores_a.insert(scores_a.end(), sa.begin(), sa.end());
      scores_b.insert(scores_b.end(), sb.begin(), sb.end());
    }
    std::vector<double> xa(a[k].begin(), a[k].end()), xb(b[k].begin(), b[k].end());
    c.mean_presentation_correlation += pearson(xa, xb) / double(a.size());
    all_a.insert(all_a.end(), xa.begin(), xa.end());
    all_b.insert(all_b.end(), xb.begin(), xb.end());
    agree += winner(a[k]) == winner(b[k]) ? 1 : 0;
    for (auto v : a[k]) c.reference_spikes += v;
    for (auto v : b[k]) c.candidate_spikes += v;
  }
  c.correlation = pearson(all_a, all_b);
  c.winner_agreement = double(agree) / double(a.size());
  if (!labels.empty()) {
    c.score_correlation = pearson(scores_a, scores_b);
    c.best_label_agreement = double(best_agree) / double(a.size());
  }
  return c;
}

FidelityReport measure_fidelity(const ExpertForms& expert, std::span<const std::vector<float>> rates,
                                const PresentationSchedule& schedule, std::uint64_t seed,
                                std::span<const std::int32_t> labels) {
  const auto spikes = poisson_presentations(rates, schedule, expert.reference.dt_ms, seed);
  const auto other_draw = poisson_presentations(rates, schedule, expert.reference.dt_ms, seed + 1);
  const auto conductance = run_presentations(expert, Backend::FloatConductance, spikes, rates.size(), schedule);
  const auto again = run_presentations(expert, Backend::FloatConductance, other_draw, rates.size(), schedule);
  const auto current = run_presentations(expert, Backend::FloatCurrent, spikes, rates.size(), schedule);
  const auto current_again = run_presentations(expert, Backend::FloatCurrent, other_draw, rates.size(), schedule);
  const auto fixed = run_presentations(expert, Backend::FixedCurrent, spikes, rates.size(), schedule);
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
    const auto fixed_conductance = run_presentations(expert, Backend::FixedConductance, spikes, rates.size(), schedule);
    r.conductance_quantisation = compare_counts("float_conductance", c, "fixed_conductance",
                                                fixed_conductance.excitatory_counts, labels);
  }
  return r;
}

nlohmann::json CountComparison::to_json() const {
  return {{"reference", reference},
          {"candidate", candidate},
          {"correlation", correlation},
          {"mean_presentation_correlation", mean_presentation_correlation},
          {"winner_agreement", winner_agreement},
          {"score_correlation", score_correlation},
          {"best_label_agreement", best_label_agreement},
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
  for (const auto& [name, c] : rows)
    out += fmt::format("{:<13} {:<18} {:<19} {:>7.4f} {:>7.4f} {:>7.2f} {:>7.4f} {:>7.2f} {:>8} {:>8}\n", name,
                       c->reference, c->candidate, c->correlation, c->mean_presentation_correlation, c->winner_agreement,
                       c->score_correlation, c->best_label_agreement, c->reference_spikes, c->candidate_spikes);
  return out;
}

}  // namespace neuroshard::hw
