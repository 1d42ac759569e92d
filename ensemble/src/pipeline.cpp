#include "neuroshard/ensemble/pipeline.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <mutex>
#include <optional>
#include <sstream>

#include "neuroshard/core/simulator.hpp"
#include "neuroshard/ensemble/atomic_file.hpp"
#include "neuroshard/ensemble/distributed_scores.hpp"
#include "neuroshard/ensemble/expert_placement.hpp"
#include "neuroshard/ensemble/fusion.hpp"
#include "neuroshard/ensemble/ground_truth.hpp"
#include "neuroshard/ensemble/input_gain.hpp"
#include "neuroshard/ensemble/metrics.hpp"
#include "neuroshard/ensemble/model_file.hpp"
#include "neuroshard/ensemble/sad.hpp"
#include "neuroshard/ensemble/similarity_files.hpp"
#include "neuroshard/ensemble/stable_hash.hpp"
#include "neuroshard/ensemble/template_readout.hpp"
#include "neuroshard/ensemble/training.hpp"
#include "neuroshard/ensemble/traverse.hpp"

#ifndef NEUROSHARD_VERSION
#define NEUROSHARD_VERSION "unknown"
#endif

namespace neuroshard::ensemble {

namespace fs = std::filesystem;
using nlohmann::json;

struct VprPipeline::Data {
  std::vector<std::string> names;                  // file name of every place
  std::vector<std::vector<PlaceImage>> references;  // per reference traverse, every place
  std::vector<PlaceImage> queries;
  std::optional<GroundTruth> truth_file;  // over every place of the data, when the protocol gives a file
};

// The places of this rank's experts of one block set: contiguous, counted from the set's first
// place (the rank's columns of the set's score matrices).
struct VprPipeline::OwnPlaces {
  std::size_t first = 0, count = 0;
};

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

Traverse open_traverse(const TraverseSpec& spec, const fs::path& root) {
  if (!spec.list.empty()) return traverse_from_list(spec.list.is_absolute() ? spec.list : root / spec.list);
  return traverse_from_folder(spec.folder.is_absolute() ? spec.folder : root / spec.folder, spec.pattern);
}

// Serialises progress reports from worker threads.
class ProgressCounter {
 public:
  ProgressCounter(const StageProgress& report, std::string stage, std::size_t total)
      : report_(report), stage_(std::move(stage)), total_(total) {
    if (report_) report_(stage_, 0, total_);
  }
  void add(std::size_t n = 1) {
    const std::size_t done = done_ += n;
    if (!report_) return;
    std::lock_guard lock(mutex_);
    report_(stage_, done, total_);
  }

 private:
  const StageProgress& report_;
  std::string stage_;
  std::size_t total_;
  std::atomic<std::size_t> done_{0};
  std::mutex mutex_;
};

json read_json(const fs::path& file, const std::string& needed_by) {
  std::ifstream in(file);
  if (!in) throw DataError(fmt::format("{} needs {}; run the earlier stage first", needed_by, file.string()));
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw DataError(fmt::format("{} is not valid JSON: {}", file.string(), e.what()));
  }
}

// calibration.json as the calibrate stage wrote it, checked field by field: theta_h a count,
// chosen_on a text, curve a list, and the fusion rule the configuration asks for.
json read_calibration(const fs::path& file, const std::string& needed_by, std::string_view fusion) {
  json calibration = read_json(file, needed_by);
  if (!calibration.is_object()) throw DataError(fmt::format("{}: expected a JSON object", file.string()));
  const auto refuse = [&](const char* field, const std::string& expected) {
    throw DataError(fmt::format("{}: field '{}' is {}, expected {}", file.string(), field,
                                calibration.contains(field) ? calibration[field].dump() : std::string("missing"),
                                expected));
  };
  if (!calibration.contains("theta_h") || !calibration["theta_h"].is_number_unsigned() ||
      calibration["theta_h"].get<std::uint64_t>() > UINT32_MAX)
    refuse("theta_h", "a spike count in 0 .. 2^32 - 1");
  if (!calibration.contains("chosen_on") || !calibration["chosen_on"].is_string()) refuse("chosen_on", "a text");
  if (!calibration.contains("curve") || !calibration["curve"].is_array()) refuse("curve", "a list");
  if (!calibration.contains("fusion") || calibration["fusion"] != std::string(fusion))
    refuse("fusion", fmt::format("\"{}\", the configuration's fusion rule (run the calibrate stage again)", fusion));
  return calibration;
}

// One expert's answers for the fusion; first spikes go along when the pass kept them.
ExpertAnswers answers_of(const ExpertConfig& config, const ExpertModel& model, const Responses& responses,
                         std::span<const std::uint32_t> activity) {
  ExpertAnswers answers{&model, &responses.counts, activity};
  if (responses.first_spikes.size() > 0) {
    answers.first_spikes = &responses.first_spikes;
    answers.presentation_steps = static_cast<std::size_t>(presentation_steps(config, Pass::Query));
  }
  return answers;
}

std::size_t own_place_recall(const ExpertModel& model, const SpikeCounts& queries, std::span<const std::uint32_t> activity,
                             std::size_t block_set_first, std::uint32_t theta_h, std::size_t& silent) {
  // The expert alone, asked the queries of its own places: how many does it answer correctly?
  const Eigen::Index offset = static_cast<Eigen::Index>(model.first_place - block_set_first);
  SpikeCounts own = queries.middleRows(offset, static_cast<Eigen::Index>(model.places));
  ExpertModel local = model;
  local.first_place = 0;
  const ExpertAnswers answers[] = {{&local, &own, activity}};
  const FusedScores fused = fuse(answers, 0, model.places, theta_h);
  const Evaluation e = evaluate(fused.scores, GroundTruth::index_aligned(model.places, model.places, 0), fused.silent);
  silent = e.silent;
  return static_cast<std::size_t>(e.p_at_100r * static_cast<double>(model.places) + 0.5);
}

// The `input` of a result entry: "plain", or the transformation the images went through.
std::string input_name(const ExpertConfig& c) {
  return c.input_gain.empty() ? "plain" : fmt::format("{}-input-gain", to_string(c.input_gain_rule));
}

// The non-default variants of a configuration, for method names ("" for the reference).
std::string variant_tag(const ProtocolConfig& c) {
  std::vector<std::string> tags;
  if (c.expert.stdp.pre_sign == models::PreTermSign::Depress) tags.push_back("depressing pre term");
  if (c.expert.input_gain_rule != InputGain::None)
    tags.push_back(fmt::format("{} input gain", to_string(c.expert.input_gain_rule)));
  if (c.expert.input_coding != InputCoding::Intensity) tags.push_back(std::string(to_string(c.expert.input_coding)) + " inputs");
  if (c.expert.renormalise_after_training) tags.push_back("renormalised");
  if (c.expert.weights_at_test != WeightsAtTest::Learned)
    tags.push_back(std::string(to_string(c.expert.weights_at_test)) + " weights");
  if (c.expert.theta_at_test == ThetaAtTest::Mean) tags.push_back("mean theta");
  if (c.expert.theta_at_test == ThetaAtTest::Uniform)
    tags.push_back(fmt::format("uniform theta {} mV", c.expert.theta_test_mv));
  if (c.fusion != FusionRule::MeanCount) tags.push_back(std::string(to_string(c.fusion)) + " fusion");
  if (c.theta_h_transfer == ProtocolConfig::ThetaHTransfer::PerRecordedPlace) tags.push_back("theta_h per recorded place");
  if (c.expert.query.mode != QueryMode::Exact) tags.push_back(std::string(to_string(c.expert.query.mode)) + " answers");
  std::string out;
  for (const auto& t : tags) out += ", " + t;
  return out;
}

// An expert file found on disk must be the expert of this block: the training hash does not cover
// the seed or the place ranges, which the protocol configuration sets.
void check_expert_fits(const ExpertModel& model, const fs::path& file, std::size_t block, const PlaceRange& places,
                       std::uint64_t seed) {
  if (model.block != block || model.first_place != places.first || model.places != places.size() || model.seed != seed)
    throw ModelFileError(fmt::format("{} holds expert {} of places {}..{} with seed {}; the configuration expects expert "
                                     "{} of places {}..{} with seed {} (remove it to retrain)",
                                     file.string(), model.block, model.first_place, model.first_place + model.places - 1,
                                     model.seed, block, places.first, places.last - 1, seed));
}

// The ground truth of one block set (queries and places both the range): from the protocol's
// ground-truth file when it has one, else the same place index within `tolerance`.
GroundTruth block_truth(const std::optional<GroundTruth>& file_truth, const PlaceRange& range, std::size_t tolerance) {
  if (!file_truth) return GroundTruth::index_aligned(range.size(), range.size(), tolerance);
  std::vector<std::vector<std::size_t>> correct(range.size());
  for (std::size_t q = 0; q < range.size(); ++q)
    for (std::size_t place : file_truth->correct_places(range.first + q))
      if (place >= range.first && place < range.last) correct[q].push_back(place - range.first);
  return GroundTruth(range.size(), correct);
}

// The files of a finished evaluation. They go before any stage that could change them, so that a
// run that fails never leaves the results of another run looking like its own.
void discard_results(const fs::path& out) {
  remove_report(out);
  for (const char* name : {"diagnostics.json", "predictions.csv"}) {
    std::error_code error;
    fs::remove(out / name, error);
    if (error) throw Error(fmt::format("cannot remove '{}': {}", (out / name).string(), error.message()));
  }
}

// Scores of this rank's experts for its own places of a set of `set_places` places; a rank
// without experts of the set has no column and hears nothing.
struct OwnScores {
  ScoreBlock block;
  std::vector<bool> silent;
};
OwnScores fuse_own(std::span<const ExpertAnswers> answers, std::size_t set_first, std::size_t set_places,
                   std::size_t own_first, std::size_t own_count, std::size_t queries, std::uint32_t theta_h, FusionRule rule) {
  if (answers.empty())
    return {{Eigen::MatrixXd(static_cast<Eigen::Index>(queries), 0), own_first, set_places}, std::vector<bool>(queries, true)};
  FusedScores fused = fuse(answers, set_first + own_first, own_count, theta_h, rule, set_places);
  return {{std::move(fused.scores), own_first, set_places}, std::move(fused.silent)};
}

// Every rank's JSON array on rank 0, joined in rank order (empty elsewhere).
json gather_arrays(const Communicator& comm, const json& own) {
  json all = json::array();
  for (const std::string& part : comm.gather(own.dump()))
    for (json& item : json::parse(part)) all.push_back(std::move(item));
  return all;
}

}  // namespace

VprPipeline::VprPipeline(ProtocolConfig config, fs::path out, StageProgress progress, fs::path experts,
                         const Communicator& comm)
    : config_(std::move(config)),
      out_(std::move(out)),
      experts_(experts.empty() ? out_ / "experts" : std::move(experts)),
      progress_(std::move(progress)),
      comm_(comm) {
  std::size_t index = 0;
  for (const bool calibration : {true, false}) {
    const PlaceRange& set = calibration ? config_.calibration : config_.test;
    const std::vector<PlaceBlock> blocks = place_blocks(set.first, set.last, config_.block_size);
    // Expected work in presentations: training, then the record and query passes over the set.
    std::vector<double> work;
    for (const PlaceBlock& b : blocks)
      work.push_back(double(config_.expert.epochs) * double(config_.references.size()) * double(b.last - b.first) +
                     2.0 * double(set.size()));
    const std::vector<int> ranks = place_experts(work, comm_.size());
    for (std::size_t i = 0; i < blocks.size(); ++i)
      blocks_.push_back({index++, {blocks[i].first, blocks[i].last}, calibration, ranks[i]});
  }
}

std::vector<const VprPipeline::Block*> VprPipeline::blocks_of(bool calibration, bool own_only) const {
  std::vector<const Block*> chosen;
  for (const Block& b : blocks_)
    if (b.calibration == calibration && (!own_only || b.rank == comm_.rank())) chosen.push_back(&b);
  return chosen;
}

VprPipeline::OwnPlaces VprPipeline::own_places(bool calibration) const {
  const std::vector<const Block*> own = blocks_of(calibration, true);
  const PlaceRange& set = calibration ? config_.calibration : config_.test;
  if (own.empty()) return {};
  return {own.front()->places.first - set.first, own.back()->places.last - own.front()->places.first};
}

VprPipeline::~VprPipeline() = default;

void VprPipeline::load_data() {
  if (data_) return;
  const auto start = Clock::now();
  std::vector<Traverse> traverses;
  for (const auto& spec : config_.references) traverses.push_back(open_traverse(spec, config_.data_root));
  traverses.push_back(open_traverse(config_.query, config_.data_root));
  if (config_.frame_filter) {
    const fs::path filter = config_.frame_filter->is_absolute() ? *config_.frame_filter : config_.data_root / *config_.frame_filter;
    for (auto& t : traverses) t = apply_frame_filter(t, filter);
  }
  traverses = common_places(traverses);
  const std::size_t available = traverses.front().size();
  const std::size_t needed = std::max(config_.calibration.last, config_.test.last);
  if (needed > available)
    throw ConfigError(fmt::format("{}: places end at {} but the data under {} holds {} common places",
                                  config_.file.string(), needed, config_.data_root.string(), available));
  auto data = std::make_unique<Data>();
  if (config_.truth_file) {
    const fs::path file = config_.truth_file->is_absolute() ? *config_.truth_file : config_.data_root / *config_.truth_file;
    data->truth_file = file.extension() == ".npy" ? GroundTruth::from_npy(file, available, available)
                                                  : GroundTruth::from_csv(file, available, available);
  }
  for (auto& t : traverses) t.files.resize(needed);
  for (const auto& f : traverses.front().files) data->names.push_back(f.filename().string());
  for (std::size_t r = 0; r + 1 < traverses.size(); ++r)
    data->references.push_back(load_images(traverses[r], {}, config_.threads));
  data->queries = load_images(traverses.back(), {}, config_.threads);
  if (config_.expert.input_gain_rule == InputGain::Calibrated) {
    const PlaceRange& cal = config_.calibration;
    std::vector<std::span<const PlaceImage>> references;
    for (const auto& r : data->references) references.emplace_back(r.data() + cal.first, cal.size());
    config_.expert.input_gain =
        season_stable_gain(references, std::span<const PlaceImage>(data->queries.data() + cal.first, cal.size()),
                           config_.expert.input_gain_power, config_.expert.input_gain_max);
    const auto [low, high] = std::minmax_element(config_.expert.input_gain.begin(), config_.expert.input_gain.end());
    if (comm_.is_root())
      spdlog::info("input gain from calibration places {}..{}: {:.2f} to {:.2f}", cal.first, cal.last - 1, *low, *high);
  }
  data_ = std::move(data);
  if (comm_.is_root()) spdlog::info("loaded {} places x {} traverses from {} in {:.1f} s", needed, traverses.size(),
               config_.data_root.string(), seconds_since(start));
}

fs::path VprPipeline::expert_file(const Block& b) const {
  return experts_ / (expert_name(b.index) + ".nsx");
}
fs::path VprPipeline::counts_file(const Block& b, const char* pass) const {
  // With a theta grid the passes of every uniform theta tried by the calibrate stage are kept apart.
  if (!config_.theta_test_grid_mv.empty())
    return out_ / "counts" / fmt::format("{}-theta-{:g}mv-{:04d}.nsc", pass, config_.expert.theta_test_mv, b.index);
  return out_ / "counts" / fmt::format("{}-{:04d}.nsc", pass, b.index);
}
std::uint64_t VprPipeline::counts_hash(const Block& b, const char* pass) const {
  std::uint64_t h = stable_hash(fmt::format("{} {} {} {} {} {}", config_.expert.hash(), config_.seed, b.index,
                                            b.places.first, b.places.last, pass));
  // The images themselves, not only their names: every traverse of a route uses the same names.
  // The record passes present the first reference traverse, the query passes the queries.
  const std::vector<PlaceImage>& shown =
      std::string_view(pass).starts_with("record") ? data_->references.front() : data_->queries;
  const PlaceRange& range = block_set(b);
  for (std::size_t p = range.first; p < range.last; ++p) {
    h = stable_hash(data_->names[p], h);
    h = stable_hash(std::span<const std::uint8_t>(shown[p]), h);
  }
  // A calibrated input gain scales every rate the expert sees.
  const auto& gain = config_.expert.input_gain;
  return stable_hash(std::span(reinterpret_cast<const std::uint8_t*>(gain.data()), gain.size() * sizeof(float)), h);
}

void VprPipeline::record_stage_time(const std::string& stage, double seconds) {
  seconds = comm_.max(seconds);
  if (!comm_.is_root()) return;
  json stages = fs::exists(out_ / "stages.json") ? read_json(out_ / "stages.json", "stage timing") : json::object();
  // Training and recording resume from their files, so an interrupted stage's time is the sum of
  // its invocations; calibrate and evaluate redo all their work each time.
  const bool resumes = stage == "train" || stage == "record";
  const json* before = stages.contains(stage) ? &stages[stage] : nullptr;
  stages[stage] = resumes && before && before->is_number() ? before->get<double>() + seconds : seconds;
  fs::create_directories(out_);
  write_file_atomically(out_ / "stages.json", stages.dump(2));
}

void VprPipeline::train() {
  load_data();
  const auto start = Clock::now();
  const std::uint64_t hash = config_.expert.training_hash();
  std::vector<const Block*> pending;
  std::vector<const Block*> own = blocks_of(true, true);
  for (const Block* b : blocks_of(false, true)) own.push_back(b);
  for (const Block* b : own) {
    if (fs::exists(expert_file(*b)))  // a finished expert of this configuration: keep it
      check_expert_fits(load_expert(expert_file(*b), hash), expert_file(*b), b->index, b->places, config_.seed);
    else
      pending.push_back(b);
  }
  fs::create_directories(experts_);
  std::size_t total = 0;
  for (const Block* b : pending)
    total += static_cast<std::size_t>(config_.expert.epochs) * config_.references.size() * b->places.size();
  // The whole run's figures, summed over the ranks.
  std::size_t all_trained = 0, all_total = 0;
  for (const std::string& part : comm_.gather(fmt::format("{} {}", own.size() - pending.size(), total))) {
    std::size_t trained = 0, presentations = 0;
    std::istringstream(part) >> trained >> presentations;
    all_trained += trained;
    all_total += presentations;
  }
  if (comm_.is_root())
    spdlog::info("train: {} experts, {} already trained, {} presentations to go{}", blocks_.size(), all_trained, all_total,
                 comm_.size() > 1 ? fmt::format(" over {} ranks", comm_.size()) : "");
  ProgressCounter counter(progress_, "train", total);
  parallel_for(pending.size(), config_.threads, [&](std::size_t i) {
    const Block& b = *pending[i];
    PlaceImages references;
    for (const auto& traverse : data_->references)
      references.emplace_back(traverse.data() + b.places.first, b.places.size());
    ExpertModel model = train_expert(config_.expert,
                                     initial_expert(config_.expert, config_.seed, b.index, b.places.first, b.places.size()),
                                     references, [&](std::size_t, std::size_t) { counter.add(); });
    save_expert(expert_file(b), model);
    spdlog::debug("expert {} (places {}..{}) trained and saved by rank {}", b.index, b.places.first, b.places.last - 1,
                  comm_.rank());
  });
  record_stage_time("train", seconds_since(start));
}

std::vector<ExpertModel> VprPipeline::load_experts(bool calibration, bool own_only) const {
  std::vector<ExpertModel> experts;
  for (const Block* b : blocks_of(calibration, own_only)) {
    if (!fs::exists(expert_file(*b)))
      throw DataError(fmt::format("expert {} is missing ({}); run the train stage first", b->index,
                                  expert_file(*b).string()));
    experts.push_back(load_expert(expert_file(*b), config_.expert.training_hash()));
    check_expert_fits(experts.back(), expert_file(*b), b->index, b->places, config_.seed);
  }
  return experts;
}

std::vector<Responses> VprPipeline::responses(bool calibration, Pass pass, const std::string& stage, bool own_only) {
  load_data();
  const char* name = pass == Pass::Record ? "record" : "query";
  // Only first-spike fusion reads first spikes, and only those of the queries.
  const bool first_spikes = pass == Pass::Query && config_.fusion == FusionRule::FirstSpike;
  const std::string first_name = std::string(name) + "-first-spikes";
  const std::vector<const Block*> chosen = blocks_of(calibration, own_only);
  const std::vector<ExpertModel> experts = load_experts(calibration, own_only);
  std::vector<Responses> responses(chosen.size());
  std::vector<std::size_t> pending;
  fs::create_directories(out_ / "counts");
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    const Block& b = *chosen[i];
    if (!fs::exists(counts_file(b, name)) || (first_spikes && !fs::exists(counts_file(b, first_name.c_str())))) {
      pending.push_back(i);
      continue;
    }
    responses[i].counts = load_counts(counts_file(b, name), counts_hash(b, name)).counts;
    if (first_spikes)
      responses[i].first_spikes = load_counts(counts_file(b, first_name.c_str()), counts_hash(b, first_name.c_str())).counts;
  }
  const PlaceRange& range = calibration ? config_.calibration : config_.test;
  ProgressCounter counter(progress_, stage, pending.size() * range.size());
  parallel_for(pending.size(), config_.threads, [&](std::size_t n) {
    const std::size_t i = pending[n];
    const Block& b = *chosen[i];
    const std::vector<PlaceImage>& source = pass == Pass::Record ? data_->references.front() : data_->queries;
    responses[i] = respond(config_.expert, experts[i], std::span(source).subspan(range.first, range.size()), pass,
                           [&](std::size_t, std::size_t) { counter.add(); });
    if (first_spikes)
      save_counts(counts_file(b, first_name.c_str()),
                  {b.index, first_name, counts_hash(b, first_name.c_str()), responses[i].first_spikes});
    else
      responses[i].first_spikes = {};  // what a pass loaded from its file holds
    save_counts(counts_file(b, name), {b.index, name, counts_hash(b, name), responses[i].counts});
  });
  return responses;
}

void VprPipeline::record() {
  const auto start = Clock::now();
  // With a theta grid the record passes depend on the theta the calibrate stage chooses: calibrate
  // records the calibration block for every theta of the grid, evaluate the test block for the chosen one.
  if (!config_.theta_test_grid_mv.empty()) {
    if (comm_.is_root()) spdlog::info("record: deferred to calibrate and evaluate (the uniform theta is chosen there)");
    record_stage_time("record", seconds_since(start));
    return;
  }
  responses(true, Pass::Record, "record");
  responses(false, Pass::Record, "record");
  record_stage_time("record", seconds_since(start));
}

void VprPipeline::calibrate() {
  if (comm_.is_root()) discard_results(out_);
  const auto start = Clock::now();
  load_data();  // the ground truth below reads it before any pass does
  const auto experts = load_experts(true);
  const std::size_t n = config_.calibration.size();
  const OwnPlaces own = own_places(true);
  // Every theta_h (and every uniform theta of a theta grid) scored on every rank's places; the
  // choice is made on rank 0 and sent to all.
  std::optional<GroundTruth> truth;
  if (comm_.is_root()) truth = block_truth(data_->truth_file, config_.calibration, config_.tolerance);
  const bool theta_grid = !config_.theta_test_grid_mv.empty();
  const std::vector<double> thetas_test =
      theta_grid ? std::vector<double>(config_.theta_test_grid_mv.begin(), config_.theta_test_grid_mv.end())
                 : std::vector<double>{config_.expert.theta_test_mv};
  json curve = json::array();
  double best = -1.0, best_theta_test = thetas_test.front();
  for (const double theta_test : thetas_test) {
    config_.expert.theta_test_mv = theta_test;
    const auto record = responses(true, Pass::Record, "record");
    const auto queries = responses(true, Pass::Query, "calibration queries");
    std::vector<std::vector<std::uint32_t>> activity;
    std::vector<ExpertAnswers> answers;
    for (std::size_t i = 0; i < experts.size(); ++i) activity.push_back(place_activity(record[i].counts));
    for (std::size_t i = 0; i < experts.size(); ++i)
      answers.push_back(answers_of(config_.expert, experts[i], queries[i], activity[i]));
    std::vector<bool> silent;
    for (std::size_t t = 0; t < config_.theta_h_grid.size(); ++t) {
      const std::uint32_t theta = config_.theta_h_grid[t];
      const OwnScores fused = fuse_own(answers, config_.calibration.first, n, own.first, own.count, n, theta, config_.fusion);
      if (t == 0) silent = gather_silent(comm_, fused.silent);  // the same for every theta_h
      const RankedPlaces ranked = gather_ranking(comm_, fused.block);
      if (!comm_.is_root()) continue;
      const double p = ensemble::evaluate(ranked, *truth, silent).p_at_100r;
      json point = {{"theta_h", theta}, {"p_at_100r", p}};
      if (theta_grid) point["theta_test_mv"] = theta_test;
      curve.push_back(point);
      if (p > best) {
        best = p;
        theta_h_ = theta;
        best_theta_test = theta_test;
      }
    }
  }
  theta_h_ = static_cast<std::uint32_t>(std::stoul(comm_.broadcast(std::to_string(theta_h_))));
  config_.expert.theta_test_mv = std::stod(comm_.broadcast(fmt::format("{:.17g}", best_theta_test)));
  const auto record = responses(true, Pass::Record, "record");
  const auto queries = responses(true, Pass::Query, "calibration queries");
  std::vector<std::vector<std::uint32_t>> activity;
  for (std::size_t i = 0; i < experts.size(); ++i) activity.push_back(place_activity(record[i].counts));
  json per_expert = json::array();
  for (std::size_t i = 0; i < experts.size(); ++i) {
    std::size_t silent_own = 0;
    const std::size_t kept =
        own_place_recall(experts[i], queries[i].counts, activity[i], config_.calibration.first, 0, silent_own);
    per_expert.push_back({{"expert", experts[i].block},
                          {"first_place", experts[i].first_place},
                          {"own_places_r1_kept", double(kept) / double(experts[i].places)},
                          {"mean_spikes_per_query", queries[i].counts.cast<double>().sum() / double(n)},
                          {"mean_spikes_per_record_image", record[i].counts.cast<double>().sum() / double(n)}});
  }
  per_expert = gather_arrays(comm_, per_expert);
  if (comm_.is_root()) {
    json result = {{"theta_h", theta_h_}, {"fusion", to_string(config_.fusion)}, {"experts", per_expert},
                   {"p_at_100r", best},
                   {"chosen_on", fmt::format("calibration places {}..{} ({} experts), best P@100R over the grid{}, "
                                             "first of equals",
                                             config_.calibration.first, config_.calibration.last - 1,
                                             blocks_of(true, false).size(),
                                             theta_grid ? "s of theta_test_mv and theta_h" : "")},
                   {"curve", curve}};
    if (theta_grid) result["theta_test_mv"] = config_.expert.theta_test_mv;
    write_file_atomically(out_ / "calibration.json", result.dump(2));
    spdlog::info("calibrate: theta_h = {}{} (P@100R {:.3f} on the calibration block)", theta_h_,
                 theta_grid ? fmt::format(", uniform theta {} mV", config_.expert.theta_test_mv) : "", best);
  }
  record_stage_time("calibrate", seconds_since(start));
}

void VprPipeline::adopt_calibrated_theta_test(const json& calibration, const fs::path& file) {
  if (config_.theta_test_grid_mv.empty()) return;
  std::string value;
  if (comm_.is_root()) {
    const json* theta = calibration.contains("theta_test_mv") ? &calibration["theta_test_mv"] : nullptr;
    const bool in_grid = theta && theta->is_number() &&
                         std::find(config_.theta_test_grid_mv.begin(), config_.theta_test_grid_mv.end(),
                                   theta->get<double>()) != config_.theta_test_grid_mv.end();
    if (!in_grid)
      throw DataError(fmt::format("{}: field 'theta_test_mv' is {}, expected one of the configuration's "
                                  "regularisation.theta_test_grid_mv (run the calibrate stage again)",
                                  file.string(), theta ? theta->dump() : std::string("missing")));
    value = fmt::format("{:.17g}", theta->get<double>());
  }
  config_.expert.theta_test_mv = std::stod(comm_.broadcast(value));
}

void VprPipeline::evaluate() {
  if (comm_.is_root()) discard_results(out_);
  const auto start = Clock::now();
  // calibration.json is read by rank 0, which sends theta_h to the others.
  const json calibration = comm_.is_root()
                               ? read_calibration(out_ / "calibration.json", "evaluate", to_string(config_.fusion))
                               : json::object();
  const auto calibrated = static_cast<std::uint32_t>(std::stoul(
      comm_.broadcast(comm_.is_root() ? std::to_string(calibration.at("theta_h").get<std::uint32_t>()) : "")));
  theta_h_ = config_.test_theta_h(calibrated);
  adopt_calibrated_theta_test(calibration, out_ / "calibration.json");
  if (comm_.is_root() && theta_h_ != calibrated)
    spdlog::info("evaluate: theta_h = {} on the test block ({} on the calibration block, per recorded place)", theta_h_,
                 calibrated);
  const auto experts = load_experts(false);
  // The record pass only matters when neurons are masked or weighted by their activity: with
  // theta_h = 0 and mean-count fusion it is skipped (and so is the theta_h curve below).
  const bool record_needed = theta_h_ > 0 || config_.fusion == FusionRule::InverseActivity;
  const auto record = record_needed ? responses(false, Pass::Record, "record") : std::vector<Responses>{};
  const auto queries = responses(false, Pass::Query, "test queries");
  const std::size_t n = config_.test.size();
  const OwnPlaces own = own_places(false);
  std::vector<std::vector<std::uint32_t>> activity;
  std::vector<ExpertAnswers> answers;
  for (std::size_t i = 0; i < experts.size(); ++i)
    activity.push_back(record_needed ? place_activity(record[i].counts)
                                     : std::vector<std::uint32_t>(config_.expert.excitatory, 0));
  for (std::size_t i = 0; i < experts.size(); ++i)
    answers.push_back(answers_of(config_.expert, experts[i], queries[i], activity[i]));
  auto fuse_at = [&](std::uint32_t theta) {
    return fuse_own(answers, config_.test.first, n, own.first, own.count, n, theta, config_.fusion);
  };

  // Each method's scores stay on the ranks in column blocks; rank 0 receives their rankings.
  struct Scored {
    std::string method;
    RankedPlaces ranked;
    std::vector<bool> silent;
    std::vector<TunedParameter> tuned;
    std::string kind = "ensemble";
    std::string input = "plain";
    bool regularised = false;
    int sequence_length = 1;
    bool recommended = false;
    std::string similarity_file{};   // on rank 0: its similarity matrix, relative to OUT
    std::vector<bool> reproduces{};  // per truth of the report: the file gives the same answers
  };
  std::vector<Scored> methods;
  // The report's ground truths, on rank 0: the protocol's tolerance, then the second one reported.
  struct ReportTruth {
    std::size_t tolerance;
    std::string suffix;  // of the method names
    GroundTruth truth;
  };
  std::vector<ReportTruth> truths;
  if (comm_.is_root()) {
    truths.push_back({config_.tolerance, "", block_truth(data_->truth_file, config_.test, config_.tolerance)});
    if (config_.also_tolerance && *config_.also_tolerance != config_.tolerance)
      truths.push_back({*config_.also_tolerance, fmt::format(" [tolerance {}]", *config_.also_tolerance),
                        block_truth(data_->truth_file, config_.test, *config_.also_tolerance)});
  }
  // Every method's whole score matrix goes to OUT/similarity/ as soon as it is made (one at a
  // time on rank 0), with whether its float32 scores give the method's answers.
  SimilarityFiles similarity_files(out_);
  double similarity_seconds = 0.0;  // rank 0's time for them, logged
  std::size_t similarity_moved = 0;
  double similarity_largest_move = 0.0;
  const auto write_similarity = [&](Scored& scored, const SimilarityMatrix& similarity) {
    const auto started = Clock::now();
    similarity_moved += similarity.moved;
    similarity_largest_move = std::max(similarity_largest_move, similarity.largest_move);
    scored.similarity_file = similarity_files.write(scored.method, similarity);
    for (const ReportTruth& t : truths)
      scored.reproduces.push_back(same_answers(evaluate_similarity(similarity, t.truth),
                                               ensemble::evaluate(scored.ranked, t.truth, scored.silent)));
    similarity_seconds += seconds_since(started);
  };
  const auto keep_similarity = [&](Scored& scored, const ScoreBlock& block) {  // collective
    const auto started = Clock::now();
    const SimilarityMatrix similarity = gather_similarity(comm_, block, scored.silent);
    similarity_seconds += seconds_since(started);
    if (comm_.is_root()) write_similarity(scored, similarity);
  };
  const std::string gained_input = input_name(config_.expert);
  std::string chosen_on = comm_.is_root() ? calibration.at("chosen_on").get<std::string>() : std::string();
  if (theta_h_ != calibrated)
    chosen_on += fmt::format("; {} there, scaled to the test block's {} recorded places", calibrated, config_.test.size());
  const TunedParameter theta_param{"theta_h", theta_h_, chosen_on};
  std::vector<TunedParameter> method_tuned{theta_param};
  if (!config_.theta_test_grid_mv.empty())
    method_tuned.push_back({"theta_test_mv", config_.expert.theta_test_mv, chosen_on});
  // A method's single-query scores and, after them, the same with every sequence length.
  const auto add_with_sequences = [&](Scored single, const ScoreBlock& block) {
    const std::vector<ScoreBlock> sequences = sequence_blocks(comm_, block, config_.sequence_lengths);
    const std::vector<bool> single_silent = single.silent;
    const std::string name = single.method;
    const std::size_t single_at = methods.size();
    methods.push_back(std::move(single));
    keep_similarity(methods.back(), block);
    for (std::size_t i = 0; i < sequences.size(); ++i) {
      Scored seq = methods[single_at];  // not the previous length's entry: its tuned parameters too
      const int length = config_.sequence_lengths[i];
      seq.method = fmt::format("{} + sequence L={}", name, length);
      seq.ranked = gather_ranking(comm_, sequences[i]);
      seq.silent = comm_.is_root() && !single_silent.empty() ? sequence_silent(single_silent, length) : std::vector<bool>{};
      seq.tuned.push_back({"sequence_length", length, "reported"});
      seq.sequence_length = length;
      seq.similarity_file.clear();
      seq.reproduces.clear();
      methods.push_back(std::move(seq));
      keep_similarity(methods.back(), sequences[i]);
    }
  };
  if (config_.sad) {
    // SAD against every reference traverse on its own and, with several, a place's best SAD over
    // its reference images; on the plain images and on the gained ones the experts see.
    const auto own_first = static_cast<std::ptrdiff_t>(config_.test.first + own.first);
    const std::vector<PlaceImage> qs(data_->queries.begin() + static_cast<std::ptrdiff_t>(config_.test.first),
                                     data_->queries.begin() + static_cast<std::ptrdiff_t>(config_.test.last));
    const std::size_t traverses = data_->references.size();
    std::vector<std::pair<std::string, std::span<const float>>> inputs{{"plain", {}}};
    if (!config_.expert.input_gain.empty()) inputs.emplace_back(gained_input, config_.expert.input_gain);
    for (const auto& [input, gain] : inputs) {
      const std::string on = input == "plain" ? "" : fmt::format(" ({} input gain)", to_string(config_.expert.input_gain_rule));
      Eigen::MatrixXd best;
      for (std::size_t r = 0; r < traverses; ++r) {
        const auto& references = data_->references[r];
        const std::vector<PlaceImage> refs(references.begin() + own_first,
                                           references.begin() + own_first + static_cast<std::ptrdiff_t>(own.count));
        Eigen::MatrixXd scores = sad_scores(refs, qs, config_.threads, gain);
        if (traverses > 1) {
          const ScoreBlock one{scores, own.first, n};
          methods.push_back({fmt::format("sad{} [reference {}]", on, config_.references[r].folder.generic_string()),
                             gather_ranking(comm_, one), {}, {}, "sad", input});
          keep_similarity(methods.back(), one);
        }
        best = r == 0 ? std::move(scores) : Eigen::MatrixXd(best.cwiseMax(scores));
      }
      const std::string name = traverses > 1 ? fmt::format("sad{} [best of {} reference traverses]", on, traverses)
                                             : "sad" + on;
      const ScoreBlock block{std::move(best), own.first, n};
      add_with_sequences({name, gather_ranking(comm_, block), {}, {}, "sad", input}, block);
    }
  }
  std::vector<bool> silent;  // on rank 0: the queries no expert answered (whatever theta_h)
  std::size_t regularised = 0;  // the index of the regularised ensemble in methods (kept just before it)
  std::optional<std::size_t> templates_at;  // and of the templates
  {
    const std::string tag = variant_tag(config_);
    const OwnScores kept = fuse_at(0);
    silent = gather_silent(comm_, kept.silent);
    methods.push_back({"ensemble-snn (hyperactive kept" + tag + ")", gather_ranking(comm_, kept.block), silent,
                       {{"theta_h", 0, "disabled"}}, "ensemble", gained_input, false, 1, config_.recommended});
    keep_similarity(methods.back(), kept.block);
    const OwnScores reg = fuse_at(theta_h_);
    regularised = methods.size();
    add_with_sequences({"ensemble-snn (regularised" + tag + ")", gather_ranking(comm_, reg.block), silent, method_tuned,
                        "ensemble", gained_input, true, 1, config_.recommended},
                       reg.block);
  }

  if (config_.templates) {
    // The queries as the experts see them (their input rates), whatever the input coding.
    Eigen::MatrixXf inputs(Eigen::Index(config_.expert.inputs), Eigen::Index(n));
    for (std::size_t q = 0; q < n; ++q) {
      const std::vector<float> rates = input_rates(data_->queries[config_.test.first + q], config_.expert);
      inputs.col(Eigen::Index(q)) = Eigen::Map<const Eigen::VectorXf>(rates.data(), Eigen::Index(rates.size()));
    }
    const ScoreBlock templates{template_scores_of_inputs(experts, std::move(inputs), config_.test.first + own.first,
                                                         own.count, config_.threads),
                               own.first, n};
    templates_at = methods.size();
    methods.push_back({"ensemble templates (learned weights, no spikes)", gather_ranking(comm_, templates), {}, {},
                       "templates", gained_input});
    keep_similarity(methods.back(), templates);
  }

  // Diagnostics: how each expert does on its own places, and how theta_h would do on the test
  // block (for analysis only: theta_h is chosen on the calibration block).
  json per_expert = json::array();
  for (std::size_t i = 0; i < experts.size(); ++i) {
    std::size_t silent_kept = 0, silent_reg = 0;
    const SpikeCounts& counts = queries[i].counts;
    const std::size_t kept = own_place_recall(experts[i], counts, activity[i], config_.test.first, 0, silent_kept);
    const std::size_t reg = own_place_recall(experts[i], counts, activity[i], config_.test.first, theta_h_, silent_reg);
    std::size_t hyperactive = 0, assigned = 0;
    for (std::size_t e = 0; e < activity[i].size(); ++e) {
      hyperactive += theta_h_ > 0 && activity[i][e] >= theta_h_;
      assigned += experts[i].assignment[e] != kUnassigned;
    }
    per_expert.push_back({{"expert", experts[i].block},
                          {"first_place", experts[i].first_place},
                          {"places", experts[i].places},
                          {"own_places_r1_kept", double(kept) / double(experts[i].places)},
                          {"own_places_r1_regularised", double(reg) / double(experts[i].places)},
                          {"mean_spikes_per_query", counts.cast<double>().sum() / double(n)},
                          {"assigned_neurons", assigned},
                          {"hyperactive_neurons", hyperactive}});
  }
  per_expert = gather_arrays(comm_, per_expert);
  // Neuron precision (the paper's comparison): of the test queries that made a neuron fire, the
  // fraction that show the neuron's own place; hyperactive neurons against the others. Each rank
  // lists its neurons' precisions in expert order; rank 0 sums them in that order.
  json precisions = json::array();
  for (std::size_t i = 0; i < experts.size(); ++i)
    for (std::size_t e = 0; e < experts[i].assignment.size(); ++e) {
      if (experts[i].assignment[e] == kUnassigned) continue;
      const std::size_t own_place = experts[i].first_place - config_.test.first + static_cast<std::size_t>(experts[i].assignment[e]);
      std::size_t fired = 0, right = 0;
      for (Eigen::Index q = 0; q < queries[i].counts.rows(); ++q)
        if (queries[i].counts(q, static_cast<Eigen::Index>(e)) > 0) {
          ++fired;
          right += static_cast<std::size_t>(q) >= (own_place > config_.tolerance ? own_place - config_.tolerance : 0) &&
                   static_cast<std::size_t>(q) <= own_place + config_.tolerance;
        }
      if (fired == 0) continue;
      const bool hyperactive = theta_h_ > 0 && activity[i][e] >= theta_h_;
      precisions.push_back({hyperactive, double(right) / double(fired)});
    }
  precisions = gather_arrays(comm_, precisions);
  std::vector<std::pair<std::uint32_t, RankedPlaces>> test_curve_rankings;
  for (std::uint32_t theta : record_needed ? config_.theta_h_grid : std::vector<std::uint32_t>{})
    test_curve_rankings.emplace_back(theta, gather_ranking(comm_, fuse_at(theta).block));

  // The rest is rank 0's: the single-network baseline, the metrics and the files.
  if (!comm_.is_root()) {
    record_stage_time("evaluate", seconds_since(start));
    return;
  }
  if (config_.single_snn) {
    // The earlier single network: one excitatory neuron per place, trained on every test place.
    ExpertConfig single = config_.expert;
    single.excitatory = n;
    const fs::path file = experts_ / "single-snn.nsx";
    const Block whole{1'000'000, config_.test, false, 0};
    ExpertModel model;
    if (fs::exists(file)) {
      model = load_expert(file, single.training_hash());
      check_expert_fits(model, file, whole.index, config_.test, config_.seed);
    } else {
      PlaceImages references;
      for (const auto& traverse : data_->references) references.emplace_back(traverse.data() + config_.test.first, n);
      ProgressCounter counter(progress_, "single SNN", static_cast<std::size_t>(single.epochs) * references.size() * n);
      model = train_expert(single, initial_expert(single, config_.seed, whole.index, config_.test.first, n), references,
                           [&](std::size_t, std::size_t) { counter.add(); });
      save_expert(file, model);
    }
    const SpikeCounts answers_single =
        respond(single, model, std::span(data_->queries).subspan(config_.test.first, n), Pass::Query).counts;
    const std::vector<std::uint32_t> no_activity(n, 0);
    const ExpertAnswers one[] = {{&model, &answers_single, no_activity}};
    FusedScores fused = fuse(one, config_.test.first, n, 0);
    methods.push_back({"single-snn (one neuron per place)", rank_places(fused.scores, 0, n), fused.silent, {},
                       "single-snn", gained_input});
    write_similarity(methods.back(), similarity_matrix(fused.scores, fused.silent));
  }

  json stages = fs::exists(out_ / "stages.json") ? read_json(out_ / "stages.json", "evaluate") : json::object();
  stages["evaluate"] = seconds_since(start);
  std::vector<StageTime> stage_seconds;
  for (const char* stage : {"train", "record", "calibrate", "evaluate"})
    if (stages.contains(stage)) stage_seconds.push_back({stage, stages[stage].get<double>()});

  results_.clear();
  for (std::size_t t = 0; t < truths.size(); ++t) {
    const GroundTruth& truth = truths[t].truth;
    const std::string described = truth_description(truths[t].tolerance);
    const std::string truth_file =
        similarity_files.write_ground_truth(ground_truth_name(truths[t].tolerance, config_.tolerance), truth);
    for (const Scored& m : methods)
      results_.push_back({config_.protocol, m.method + truths[t].suffix, described,
                          ensemble::evaluate(m.ranked, truth, m.silent), m.tuned, config_.seed, stage_seconds,
                          NEUROSHARD_VERSION, m.kind, m.input, m.regularised, m.sequence_length, m.recommended,
                          m.similarity_file, truth_file, m.reproduces[t]});
  }
  spdlog::info("evaluate: {} similarity matrices ({} x {}) and {} ground truths written to {} in {:.1f} s; to keep "
               "the order of the scores in float32, {} distinct scores took a float above their nearest (by at most {:.2g})",
               methods.size(), n, n, truths.size(), out_.string(), similarity_seconds, similarity_moved,
               similarity_largest_move);
  for (const MethodResult& r : results_)
    if (!r.similarity_reproduces)
      spdlog::warn("{}: its scores rounded to float32 in {} give other answers than the reported ones", r.method,
                   r.similarity_file);

  struct PrecisionSum {
    double sum = 0.0;
    std::size_t neurons = 0;
  } hyper, other;
  for (const json& neuron : precisions) {
    PrecisionSum& bucket = neuron[0].get<bool>() ? hyper : other;
    bucket.sum += neuron[1].get<double>();
    ++bucket.neurons;
  }
  const json neuron_precision = {
      {"definition", "per assigned neuron that fired at a test query: correct queries / queries at which it fired; "
                     "mean over neurons"},
      {"hyperactive", {{"neurons", hyper.neurons}, {"mean_precision", hyper.neurons ? hyper.sum / double(hyper.neurons) : 0.0}}},
      {"other", {{"neurons", other.neurons}, {"mean_precision", other.neurons ? other.sum / double(other.neurons) : 0.0}}}};
  // Where the answers go wrong: at the choice of the expert (the best place lies in another
  // expert's block than the query's own place) or inside the right expert.
  std::vector<std::size_t> block_of(n);
  for (const Block* b : blocks_of(false, false))
    for (std::size_t p = b->places.first; p < b->places.last; ++p) block_of[p - config_.test.first] = b->index;
  std::size_t answered = 0;
  for (std::size_t q = 0; q < n; ++q) answered += !silent[q];
  auto right_expert_chosen = [&](const Scored& m) {
    std::size_t right = 0;
    for (std::size_t q = 0; q < n; ++q) {
      const auto best = m.ranked.places_of(q);
      right += !silent[q] && !best.empty() && block_of[best.front()] == block_of[q];
    }
    return answered ? double(right) / double(answered) : 0.0;
  };
  json chosen = {{"hyperactive_kept", right_expert_chosen(methods[regularised - 1])},
                 {"regularised", right_expert_chosen(methods[regularised])}};
  if (templates_at) chosen["templates"] = right_expert_chosen(methods[*templates_at]);
  const json decision = {
      {"definition", "answered queries whose best place lies in the block of the expert that covers the query's own "
                     "place (same index); the experts' own-place R@1 is per expert below"},
      {"answered_queries", answered},
      {"right_expert_chosen", chosen}};
  json test_curve = json::array();
  const GroundTruth truth = block_truth(data_->truth_file, config_.test, config_.tolerance);
  for (const auto& [theta, ranked] : test_curve_rankings)
    test_curve.push_back({{"theta_h", theta}, {"p_at_100r", ensemble::evaluate(ranked, truth, silent).p_at_100r}});
  const json diagnostics = {{"theta_h", theta_h_}, {"neuron_precision", neuron_precision}, {"decision", decision}, {"experts", per_expert}, {"theta_h_curve_test_for_analysis_only", test_curve},
                            {"theta_h_curve_calibration", calibration.at("curve")}};
  write_file_atomically(out_ / "diagnostics.json", diagnostics.dump(2));
  write_file_atomically(out_ / "predictions.csv", predictions_csv(results_));
  record_stage_time("evaluate", seconds_since(start));
  write_report(out_, results_);
}

std::string VprPipeline::truth_description(std::size_t tolerance) const {
  return config_.truth_file ? fmt::format("ground-truth file {}", config_.truth_file->string())
                            : fmt::format("same place index, tolerance {}", tolerance);
}

VprPipeline::TestSet VprPipeline::test_set() {
  load_data();
  TestSet set;
  const json calibration = read_calibration(out_ / "calibration.json", "the test set", to_string(config_.fusion));
  set.theta_h = config_.test_theta_h(calibration.at("theta_h").get<std::uint32_t>());
  adopt_calibrated_theta_test(calibration, out_ / "calibration.json");
  set.experts = load_experts(false, false);
  for (const Responses& record : responses(false, Pass::Record, "record", false))
    set.activity.push_back(place_activity(record.counts));
  set.queries.assign(data_->queries.begin() + static_cast<std::ptrdiff_t>(config_.test.first),
                     data_->queries.begin() + static_cast<std::ptrdiff_t>(config_.test.last));
  return set;
}

MethodResult VprPipeline::score(const std::string& method, const std::vector<SpikeCounts>& query_counts,
                                const TestSet& set, SimilarityFiles* files) const {
  if (query_counts.size() != set.experts.size())
    fail_parameter("scoring '{}': counts of {} experts, the test block has {}", method, query_counts.size(),
                   set.experts.size());
  std::vector<ExpertAnswers> answers;
  for (std::size_t i = 0; i < set.experts.size(); ++i) answers.push_back({&set.experts[i], &query_counts[i], set.activity[i]});
  const std::size_t n = config_.test.size();
  const FusedScores fused = fuse(answers, config_.test.first, n, set.theta_h, config_.fusion, n);
  std::vector<TunedParameter> tuned{{"theta_h", set.theta_h, "calibration.json"}};
  if (!config_.theta_test_grid_mv.empty()) tuned.push_back({"theta_test_mv", config_.expert.theta_test_mv, "calibration.json"});
  // The truth of the evaluate stage, so that scores of other answers compare with its results.
  const GroundTruth truth = block_truth(data_->truth_file, config_.test, config_.tolerance);
  MethodResult result{config_.protocol,
                      method,
                      truth_description(config_.tolerance),
                      ensemble::evaluate(fused.scores, truth, fused.silent),
                      tuned,
                      config_.seed,
                      {},
                      NEUROSHARD_VERSION,
                      "ensemble",
                      input_name(config_.expert),
                      set.theta_h > 0,
                      1,
                      config_.recommended};
  if (files) {
    const SimilarityMatrix similarity = similarity_matrix(fused.scores, fused.silent);
    result.similarity_file = files->write(method, similarity);
    result.ground_truth_file = files->write_ground_truth("ground_truth", truth);
    result.similarity_reproduces = same_answers(evaluate_similarity(similarity, truth), result.evaluation);
  }
  return result;
}

void VprPipeline::run() {
  if (comm_.is_root()) discard_results(out_);
  train();
  record();
  calibrate();
  evaluate();
}

}  // namespace neuroshard::ensemble
