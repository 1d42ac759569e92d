#include "hardware_comparison.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <regex>

#include "neuroshard/core/random.hpp"
#include "neuroshard/core/simulator.hpp"
#include "neuroshard/ensemble/data_error.hpp"
#include "neuroshard/ensemble/method_names.hpp"
#include "neuroshard/ensemble/model_file.hpp"
#include "neuroshard/ensemble/preprocess.hpp"
#include "neuroshard/ensemble/responses.hpp"
#include "neuroshard/ensemble/stable_hash.hpp"
#include "neuroshard/hw/presentation.hpp"

namespace neuroshard::tools {

namespace {

namespace fs = std::filesystem;
using ensemble::SpikeCounts;

std::string method_name(hw::Backend backend, int draw) {
  std::string name = std::string("ensemble-snn-") + hw::backend_name(backend);
  std::replace(name.begin(), name.end(), '_', '-');
  return draw == 0 ? name : name + " (another input draw)";
}

// One backend answering on one draw of the input spikes.
struct Run {
  hw::Backend backend;
  int draw;
};

// The input spikes of one expert's queries: draw 0 is keyed as it always was, so that answers kept
// from before the noise floor existed stay valid.
std::uint64_t draw_seed(std::uint64_t seed, std::size_t block, int draw) {
  return draw == 0 ? RandomStream(seed, {0x4857, block}).next_u64()
                   : RandomStream(seed, {0x4857, block, std::uint64_t(draw)}).next_u64();
}

// Everything one backend's answers of one expert depend on: what a kept counts file must match.
std::uint64_t answers_hash(const ensemble::ProtocolConfig& config, const ensemble::ExpertModel& expert,
                           Run run, const hw::ResourceProfile& profile, const hw::CompileOptions& options,
                           std::uint64_t queries_hash) {
  const hw::Backend backend = run.backend;
  std::string what = fmt::format("{} {} {} {} {}", config.expert.hash(), config.seed, expert.block, expert.first_place,
                                 hw::backend_name(backend));
  if (run.draw != 0) what += fmt::format(" draw {}", run.draw);
  // The float reference model does not depend on the chip: its answers serve every profile.
  if (backend == hw::Backend::FloatConductance) return ensemble::stable_hash(what, queries_hash);
  // The whole profile, not its name: a profile file may keep a built-in name and change a limit.
  const auto& q = options.quantiser;
  return ensemble::stable_hash(fmt::format("{} {} {} {} {} {}", what, profile.to_json().dump(), q.weight_bits,
                                           int(q.rounding), int(q.thresholds), options.mapping.hw_dt_ms),
                               queries_hash);
}

SpikeCounts to_counts(const std::vector<std::vector<std::uint32_t>>& per_presentation, std::size_t neurons) {
  SpikeCounts counts(Eigen::Index(per_presentation.size()), Eigen::Index(neurons));
  for (std::size_t k = 0; k < per_presentation.size(); ++k)
    for (std::size_t n = 0; n < neurons; ++n)
      counts(Eigen::Index(k), Eigen::Index(n)) =
          static_cast<std::uint16_t>(std::min<std::uint32_t>(per_presentation[k][n], 0xffff));
  return counts;
}

double agreement(const ensemble::Evaluation& a, const ensemble::Evaluation& b) {
  std::size_t same = 0;
  for (std::size_t q = 0; q < a.predictions.size(); ++q) same += a.predictions[q] == b.predictions[q];
  return a.predictions.empty() ? 1.0 : double(same) / double(a.predictions.size());
}

}  // namespace

hw::NamedExpert hardware_expert(const ensemble::ExpertConfig& config, const ensemble::ExpertModel& model) {
  return {fmt::format("expert-{:04d}", model.block), ensemble::answering_spec(config, model)};
}

std::vector<ensemble::ExpertModel> load_expert_folder(const fs::path& folder, const ensemble::ExpertConfig& config) {
  if (!fs::is_directory(folder))
    throw ensemble::DataError(fmt::format("{}: not a folder of trained experts", folder.string()));
  const std::regex name(R"(expert-\d{4}\.nsx)");
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(folder))
    if (entry.is_regular_file() && std::regex_match(entry.path().filename().string(), name)) files.push_back(entry.path());
  if (files.empty())
    throw ensemble::DataError(fmt::format("{}: holds no trained expert (expert-NNNN.nsx)", folder.string()));
  std::sort(files.begin(), files.end());
  std::vector<ensemble::ExpertModel> experts;
  for (const fs::path& file : files) experts.push_back(ensemble::load_expert(file, config.training_hash()));
  return experts;
}

HardwareComparison compare_backends(ensemble::VprPipeline& pipeline, const hw::ResourceProfile& profile,
                                    const hw::CompileOptions& compile_options, const ComparisonOptions& options) {
  if (options.backends.empty()) fail_parameter("compare_backends: no backend chosen");
  const ensemble::ProtocolConfig& config = pipeline.config();
  const ensemble::VprPipeline::TestSet set = pipeline.test_set();
  const std::size_t experts = set.experts.size(), queries = set.queries.size();

  std::vector<hw::NamedExpert> networks;
  for (const auto& expert : set.experts) networks.push_back(hardware_expert(config.expert, expert));
  HardwareComparison comparison{config.protocol, experts, queries, set.theta_h,
                                hw::compile(networks, profile, compile_options), {}};

  std::vector<std::vector<float>> rates;
  std::uint64_t queries_hash = ensemble::kStableHashStart;
  for (const auto& image : set.queries) {
    rates.push_back(ensemble::input_rates(image, config.expert));
    queries_hash = ensemble::stable_hash(image, queries_hash);
  }
  const hw::PresentationSchedule schedule{config.expert.initial_rest_ms, config.expert.stimulus_ms, config.expert.rest_ms};

  // answers[b][i]: backend b, test expert i. Every expert sees its own draw of the input spikes
  // (keyed by the seed and its block), the same in every backend.
  std::vector<Run> runs;
  for (const hw::Backend backend : options.backends) runs.push_back({backend, 0});
  if (options.noise_floor) runs.push_back({options.backends.front(), 1});
  std::vector<std::vector<SpikeCounts>> answers(runs.size(), std::vector<SpikeCounts>(experts));
  std::atomic<std::size_t> done{0};
  std::mutex progress_mutex;
  const std::size_t total = experts * runs.size() * queries;
  if (!options.counts_folder.empty()) fs::create_directories(options.counts_folder);
  parallel_for(experts, options.threads, [&](std::size_t i) {
    const ensemble::ExpertModel& expert = set.experts[i];
    const hw::ExpertForms& forms = comparison.report.experts[i].forms;
    std::vector<models::SpikeListSource::Spike> spikes;
    int spikes_draw = -1;
    for (std::size_t b = 0; b < runs.size(); ++b) {
      const hw::Backend backend = runs[b].backend;
      const std::uint64_t hash = answers_hash(config, expert, runs[b], profile, compile_options, queries_hash);
      const std::string name = runs[b].draw == 0 ? hw::backend_name(backend)
                                                 : fmt::format("{}-draw{}", hw::backend_name(backend), runs[b].draw);
      const fs::path file = options.counts_folder.empty()
                                ? fs::path()
                                : options.counts_folder / fmt::format("hw-{}-{:04d}.nsc", name, expert.block);
      if (!file.empty() && fs::exists(file)) {
        try {
          answers[b][i] = ensemble::load_counts(file, hash).counts;
        } catch (const ensemble::ModelFileError& e) {  // another configuration, or damaged: answer again
          spdlog::debug("{}; answering again", e.what());
        }
      }
      if (answers[b][i].rows() != Eigen::Index(queries)) {
        if (spikes_draw != runs[b].draw) {
          spikes = hw::poisson_presentations(rates, schedule, forms.dt_ms(hw::Backend::FloatConductance),
                                             draw_seed(config.seed, expert.block, runs[b].draw));
          spikes_draw = runs[b].draw;
        }
        const hw::PresentationRun run = hw::run_presentations(forms.spec(backend), spikes, queries, schedule);
        answers[b][i] = to_counts(run.excitatory_counts, forms.excitatory_size());
        if (!file.empty()) ensemble::save_counts(file, {expert.block, name, hash, answers[b][i]});
      }
      const std::size_t now = done += queries;
      if (options.progress) {
        const std::lock_guard lock(progress_mutex);
        options.progress(now, total);
      }
    }
  });

  const std::size_t energy_queries = std::min(options.energy_queries, queries);
  if (energy_queries > 0) {
    spdlog::info("pricing the first {} queries of the {} model on {} ({} experts, operations counted)", energy_queries,
                 hw::backend_name(options.priced), profile.name, experts);
    hw::measure_queries(comparison.report, std::span(rates).first(energy_queries), schedule, config.seed + 1,
                        options.priced);
  }

  for (std::size_t b = 0; b < runs.size(); ++b) {
    BackendAnswers a{runs[b].backend, runs[b].draw,
                     pipeline.score(method_name(runs[b].backend, runs[b].draw), answers[b], set, options.similarity)};
    double spikes = 0;
    for (const SpikeCounts& counts : answers[b]) spikes += counts.cast<double>().sum();
    a.spikes_per_query = queries ? spikes / double(queries) : 0.0;
    a.agreement = agreement(comparison.answers.empty() ? a.result.evaluation : comparison.answers.front().result.evaluation,
                            a.result.evaluation);
    comparison.answers.push_back(std::move(a));
  }
  return comparison;
}

std::vector<ensemble::MethodResult> HardwareComparison::results() const {
  std::vector<ensemble::MethodResult> out;
  for (const auto& a : answers) out.push_back(a.result);
  return out;
}

nlohmann::ordered_json HardwareComparison::to_json() const {
  nlohmann::ordered_json backends = nlohmann::ordered_json::array();
  for (const auto& a : answers) {
    const auto& e = a.result.evaluation;
    backends.push_back({{"backend", hw::backend_name(a.backend)},
                        {"input_draw", a.draw},
                        {"method", a.result.method},
                        {"p_at_100r", e.p_at_100r},
                        {"recall_at_5", e.recall_at(5)},
                        {"pr_auc", e.pr_auc},
                        {"silent_queries", e.silent},
                        {"ties", e.ties},
                        {"prediction_agreement", a.agreement},
                        {"agreement_with", hw::backend_name(answers.front().backend)},
                        {"spikes_per_query", a.spikes_per_query}});
  }
  const hw::CoreUsage used = report.allocation.total();
  nlohmann::ordered_json out{{"format", "neuroshard-hardware-comparison"},
                             {"format_version", 1},
                             {"protocol", protocol},
                             {"experts", experts},
                             {"queries", queries},
                             {"theta_h", theta_h},
                             {"profile", report.profile.name},
                             {"cores", report.allocation.cores.size()},
                             {"chips", report.allocation.chips},
                             {"synapse_bits", used.synapse_bits},
                             {"backends", backends}};
  if (report.queries) {
    const hw::CostReport& c = *report.queries;
    out["energy"] = {{"model", hw::backend_name(report.queries_backend)},
                     {"queries_priced", c.queries},
                     {"dynamic_energy_per_query_j", c.per_query(c.dynamic_energy_j())},
                     {"static_energy_per_query_j", c.per_query(c.static_energy_j())},
                     {"total_energy_per_query_j", c.per_query(c.total_energy_j())},
                     {"latency_per_query_s", c.per_query(c.latency_s())},
                     {"dynamic_energy_per_step_j", c.per_step(c.dynamic_energy_j())}};
  }
  return out;
}

std::string HardwareComparison::to_table() const {
  std::string out = fmt::format("{}: {} test queries through {} experts; {} on {} cores, {} chips\n", protocol, queries,
                                experts, report.profile.name, report.allocation.cores.size(), report.allocation.chips);
  std::vector<std::string> methods;
  for (const auto& a : answers) methods.push_back(a.result.method);
  const ensemble::ShortNames shown = ensemble::short_method_names(methods);
  std::size_t width = 5;
  for (const std::string& name : shown.names) width = std::max(width, name.size());
  out += fmt::format("{:<{}} {:>8} {:>8} {:>8} {:>10} {:>12} {:>14}\n", "model", width, "P@100R", "R@5", "AUC",
                     "agreement", "spikes/query", "energy/query");
  for (std::size_t i = 0; i < answers.size(); ++i) {
    const BackendAnswers& a = answers[i];
    const auto& e = a.result.evaluation;
    std::string energy = "-";
    if (a.backend == report.queries_backend && a.draw == 0 && report.queries)
      energy = fmt::format("{:.1f} uJ", 1e6 * report.queries->per_query(report.queries->dynamic_energy_j()));
    out += fmt::format("{:<{}} {:>7.1f}% {:>7.1f}% {:>8.3f} {:>9.1f}% {:>12.0f} {:>14}\n", shown.names[i], width,
                       100 * e.p_at_100r, 100 * e.recall_at(5), e.pr_auc, 100 * a.agreement, a.spikes_per_query, energy);
  }
  if (report.queries) {
    const hw::CostReport& c = *report.queries;
    out += fmt::format("energy per query of the {} model over the first {} queries: {:.1f} uJ dynamic, {:.1f} uJ with "
                       "static power; {:.2f} ms per query on chip\n",
                       hw::backend_name(report.queries_backend), c.queries, 1e6 * c.per_query(c.dynamic_energy_j()), 1e6 * c.per_query(c.total_energy_j()),
                       1e3 * c.per_query(c.latency_s()));
  }
  out += fmt::format("agreement: queries whose predicted place equals that of {}\n", shown.names.front());
  return out + ensemble::legend_text(shown);
}

}  // namespace neuroshard::tools
