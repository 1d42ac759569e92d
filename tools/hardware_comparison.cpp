#include "hardware_comparison.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <regex>

#include "neuroshard/ensemble/data_error.hpp"
#include "neuroshard/ensemble/form_comparison.hpp"
#include "neuroshard/ensemble/method_names.hpp"
#include "neuroshard/ensemble/model_file.hpp"
#include "neuroshard/ensemble/preprocess.hpp"
#include "neuroshard/ensemble/responses.hpp"
#include "neuroshard/hw/presentation.hpp"

namespace neuroshard::tools {

namespace {

namespace fs = std::filesystem;

// What a fixed-point or mapped form's answers depend on beyond the expert: the chip and the
// options. The float reference model does not depend on the chip: its answers serve every profile.
std::string form_dependencies(hw::Backend backend, const hw::ResourceProfile& profile,
                              const hw::CompileOptions& options) {
  if (backend == hw::Backend::FloatConductance) return {};
  // The whole profile, not its name: a profile file may keep a built-in name and change a limit.
  const auto& q = options.quantiser;
  return fmt::format("{} {} {} {} {}", profile.to_json().dump(), q.weight_bits, int(q.rounding), int(q.thresholds),
                     options.mapping.hw_dt_ms);
}

}  // namespace

hw::NamedExpert hardware_expert(const ensemble::ExpertConfig& config, const ensemble::ExpertModel& model) {
  return {ensemble::expert_name(model.block), ensemble::answering_spec(config, model)};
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

  // Each backend is a form of the experts the ensemble answers with.
  std::vector<ensemble::ExpertForm> forms;
  for (const hw::Backend backend : options.backends)
    forms.push_back({hw::backend_name(backend),
                     [&comparison, backend](std::size_t i) -> const NetworkSpec& {
                       return comparison.report.experts[i].forms.spec(backend);
                     },
                     form_dependencies(backend, profile, compile_options)});
  const ensemble::FormComparisonOptions form_options{options.noise_floor, options.threads, options.counts_folder, "hw",
                                                     options.progress, options.similarity};
  const std::vector<ensemble::FormAnswers> answers = ensemble::compare_forms(pipeline, forms, form_options);

  const std::size_t energy_queries = std::min(options.energy_queries, queries);
  if (energy_queries > 0) {
    std::vector<std::vector<float>> rates;
    for (std::size_t q = 0; q < energy_queries; ++q) rates.push_back(ensemble::input_rates(set.queries[q], config.expert));
    const hw::PresentationSchedule schedule{config.expert.initial_rest_ms, config.expert.stimulus_ms,
                                            config.expert.rest_ms};
    spdlog::info("pricing the first {} queries of the {} model on {} ({} experts, operations counted)", energy_queries,
                 hw::backend_name(options.priced), profile.name, experts);
    hw::measure_queries(comparison.report, rates, schedule, config.seed + 1, options.priced);
  }

  for (const ensemble::FormAnswers& a : answers) {
    const std::size_t form = std::size_t(
        std::find_if(forms.begin(), forms.end(), [&](const auto& f) { return f.name == a.form; }) - forms.begin());
    comparison.answers.push_back({options.backends[form], a.draw, a.result, a.spikes_per_query, a.agreement});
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
