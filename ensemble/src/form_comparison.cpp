#include "neuroshard/ensemble/form_comparison.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <mutex>

#include "neuroshard/core/error.hpp"
#include "neuroshard/core/random.hpp"
#include "neuroshard/core/simulator.hpp"
#include "neuroshard/ensemble/model_file.hpp"
#include "neuroshard/ensemble/preprocess.hpp"
#include "neuroshard/ensemble/responses.hpp"
#include "neuroshard/ensemble/stable_hash.hpp"
#include "neuroshard/models/presentations.hpp"

namespace neuroshard::ensemble {

namespace {

namespace fs = std::filesystem;

// One form answering on one draw of the input spikes.
struct Run {
  std::size_t form;
  int draw;
};

// The input spikes of one expert's queries: draw 0 is keyed as it always was, so that answers kept
// from before the noise floor existed stay valid.
std::uint64_t draw_seed(std::uint64_t seed, std::size_t block, int draw) {
  return draw == 0 ? RandomStream(seed, {0x4857, block}).next_u64()
                   : RandomStream(seed, {0x4857, block, std::uint64_t(draw)}).next_u64();
}

// Everything one form's answers of one expert depend on: what a kept counts file must match.
std::uint64_t answers_hash(const ProtocolConfig& config, const ExpertModel& expert, const ExpertForm& form, int draw,
                           std::uint64_t queries_hash) {
  std::string what = fmt::format("{} {} {} {} {}", config.expert.hash(), config.seed, expert.block, expert.first_place,
                                 form.name);
  if (draw != 0) what += fmt::format(" draw {}", draw);
  if (!form.depends_on.empty()) what += " " + form.depends_on;
  return stable_hash(what, queries_hash);
}

SpikeCounts to_counts(const std::vector<std::vector<std::uint32_t>>& per_presentation, std::size_t neurons) {
  SpikeCounts counts(Eigen::Index(per_presentation.size()), Eigen::Index(neurons));
  for (std::size_t k = 0; k < per_presentation.size(); ++k)
    for (std::size_t n = 0; n < neurons; ++n)
      counts(Eigen::Index(k), Eigen::Index(n)) =
          static_cast<std::uint16_t>(std::min<std::uint32_t>(per_presentation[k][n], 0xffff));
  return counts;
}

double agreement(const Evaluation& a, const Evaluation& b) {
  std::size_t same = 0;
  for (std::size_t q = 0; q < a.predictions.size(); ++q) same += a.predictions[q] == b.predictions[q];
  return a.predictions.empty() ? 1.0 : double(same) / double(a.predictions.size());
}

}  // namespace

std::string form_method_name(const std::string& form, int draw) {
  std::string name = "ensemble-snn-" + form;
  std::replace(name.begin(), name.end(), '_', '-');
  return draw == 0 ? name : name + " (another input draw)";
}

std::vector<FormAnswers> compare_forms(VprPipeline& pipeline, std::span<const ExpertForm> forms,
                                       const FormComparisonOptions& options) {
  if (forms.empty()) fail_parameter("compare_forms: no form given");
  const ProtocolConfig& config = pipeline.config();
  const VprPipeline::TestSet set = pipeline.test_set();
  const std::size_t experts = set.experts.size(), queries = set.queries.size();

  std::vector<std::vector<float>> rates;
  std::uint64_t queries_hash = kStableHashStart;
  for (const auto& image : set.queries) {
    rates.push_back(input_rates(image, config.expert));
    queries_hash = stable_hash(image, queries_hash);
  }
  const models::PresentationSchedule schedule{config.expert.initial_rest_ms, config.expert.stimulus_ms,
                                              config.expert.rest_ms};

  // answers[r][i]: run r, test expert i. Every expert sees its own draw of the input spikes
  // (keyed by the seed and its block, at the expert's own step), the same in every form.
  std::vector<Run> runs;
  for (std::size_t f = 0; f < forms.size(); ++f) runs.push_back({f, 0});
  if (options.noise_floor) runs.push_back({0, 1});
  std::vector<std::vector<SpikeCounts>> answers(runs.size(), std::vector<SpikeCounts>(experts));
  std::atomic<std::size_t> done{0};
  std::mutex progress_mutex;
  const std::size_t total = experts * runs.size() * queries;
  if (!options.counts_folder.empty()) fs::create_directories(options.counts_folder);
  parallel_for(experts, options.threads, [&](std::size_t i) {
    const ExpertModel& expert = set.experts[i];
    const double dt_ms = answering_spec(config.expert, expert).partition.dt_ms;
    std::vector<models::SpikeListSource::Spike> spikes;
    int spikes_draw = -1;
    for (std::size_t r = 0; r < runs.size(); ++r) {
      const ExpertForm& form = forms[runs[r].form];
      const std::uint64_t hash = answers_hash(config, expert, form, runs[r].draw, queries_hash);
      const std::string name = runs[r].draw == 0 ? form.name : fmt::format("{}-draw{}", form.name, runs[r].draw);
      const fs::path file = options.counts_folder.empty()
                                ? fs::path()
                                : options.counts_folder /
                                      fmt::format("{}-{}-{:04d}.nsc", options.counts_prefix, name, expert.block);
      if (!file.empty() && fs::exists(file)) {
        try {
          answers[r][i] = load_counts(file, hash).counts;
        } catch (const ModelFileError& e) {  // another configuration, or damaged: answer again
          spdlog::debug("{}; answering again", e.what());
        }
      }
      if (answers[r][i].rows() != Eigen::Index(queries)) {
        if (spikes_draw != runs[r].draw) {
          spikes = models::poisson_presentations(rates, schedule, dt_ms, draw_seed(config.seed, expert.block, runs[r].draw));
          spikes_draw = runs[r].draw;
        }
        const NetworkSpec& spec = form.spec(i);
        const auto counts = models::presentation_counts(spec, spikes, queries, schedule);
        answers[r][i] = to_counts(counts, spec.population("exc").size);
        if (!file.empty()) save_counts(file, {expert.block, name, hash, answers[r][i]});
      }
      const std::size_t now = done += queries;
      if (options.progress) {
        const std::lock_guard lock(progress_mutex);
        options.progress(now, total);
      }
    }
  });

  std::vector<FormAnswers> out;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const std::string& form = forms[runs[r].form].name;
    FormAnswers a{form, runs[r].draw, pipeline.score(form_method_name(form, runs[r].draw), answers[r], set,
                                                     options.similarity)};
    double spikes = 0;
    for (const SpikeCounts& counts : answers[r]) spikes += counts.cast<double>().sum();
    a.spikes_per_query = queries ? spikes / double(queries) : 0.0;
    a.agreement = agreement(out.empty() ? a.result.evaluation : out.front().result.evaluation, a.result.evaluation);
    out.push_back(std::move(a));
  }
  return out;
}

}  // namespace neuroshard::ensemble
