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

std::size_t winner(const std::vector<std::uint32_t>& counts) {
  return std::size_t(std::max_element(counts.begin(), counts.end()) - counts.begin());
}

}  // namespace

CountComparison compare_counts(std::string reference, const std::vector<std::vector<std::uint32_t>>& a,
                               std::string candidate, const std::vector<std::vector<std::uint32_t>>& b) {
  if (a.size() != b.size() || a.empty())
    fail_parameter("compare_counts: {} has {} presentations and {} has {}; expected the same, at least one", reference,
                   a.size(), candidate, b.size());
  CountComparison c{std::move(reference), std::move(candidate)};
  std::vector<double> all_a, all_b;
  std::size_t agree = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (a[k].size() != b[k].size()) fail_parameter("compare_counts: presentation {} has different neuron counts", k);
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
  return c;
}

FidelityReport measure_fidelity(const ExpertForms& expert, std::span<const std::vector<float>> rates,
                                const PresentationSchedule& schedule, std::uint64_t seed) {
  const auto spikes = poisson_presentations(rates, schedule, expert.reference.dt_ms, seed);
  const auto conductance = run_presentations(expert, Backend::FloatConductance, spikes, rates.size(), schedule);
  const auto current = run_presentations(expert, Backend::FloatCurrent, spikes, rates.size(), schedule);
  const auto fixed = run_presentations(expert, Backend::FixedCurrent, spikes, rates.size(), schedule);
  FidelityReport r;
  r.presentations = rates.size();
  r.mapping = compare_counts("float_conductance", conductance.excitatory_counts, "float_current", current.excitatory_counts);
  r.quantisation = compare_counts("float_current", current.excitatory_counts, "fixed_current", fixed.excitatory_counts);
  r.end_to_end = compare_counts("float_conductance", conductance.excitatory_counts, "fixed_current", fixed.excitatory_counts);
  return r;
}

nlohmann::json CountComparison::to_json() const {
  return {{"reference", reference},
          {"candidate", candidate},
          {"correlation", correlation},
          {"mean_presentation_correlation", mean_presentation_correlation},
          {"winner_agreement", winner_agreement},
          {"reference_spikes", reference_spikes},
          {"candidate_spikes", candidate_spikes}};
}

nlohmann::json FidelityReport::to_json() const {
  return {{"presentations", presentations},
          {"mapping", mapping.to_json()},
          {"quantisation", quantisation.to_json()},
          {"end_to_end", end_to_end.to_json()}};
}

std::string FidelityReport::to_table() const {
  std::string out = fmt::format("{:<14} {:<18} {:<18} {:>8} {:>10} {:>8} {:>10} {:>10}\n", "effect", "reference",
                                "candidate", "corr", "mean corr", "winner", "ref spk", "cand spk");
  for (const auto* c : {&mapping, &quantisation, &end_to_end})
    out += fmt::format("{:<14} {:<18} {:<18} {:>8.4f} {:>10.4f} {:>8.2f} {:>10} {:>10}\n",
                       c == &mapping ? "mapping" : c == &quantisation ? "quantisation" : "end to end", c->reference,
                       c->candidate, c->correlation, c->mean_presentation_correlation, c->winner_agreement,
                       c->reference_spikes, c->candidate_spikes);
  return out;
}

}  // namespace neuroshard::hw
