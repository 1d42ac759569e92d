// End-to-end benchmarks of the place-recognition library on a protocol's real, pre-processed
// images (nordland-sw by default):
//   ExpertTrainPresentation  one expert shown one place image with STDP on (single thread)
//   ExpertTestPresentation   the same expert, trained on that image, shown it with learning off
//   EnsembleQuery            one winter query through every expert of the test block (learning
//                            off, experts shared among --threads workers) and the fusion
//   EnsembleQueryMeanDrive   the same in the mean-drive query mode (expected input drive instead
//                            of input spikes, the configuration's query dt and schedule)
//   EnsembleBatchMeanDrive   a batch of --batch consecutive queries answered as the evaluate stage
//                            does, expert by expert (each expert's weights stay in the cache for the
//                            whole batch; mean-drive answers do not depend on query order), then
//                            fused: the mode's throughput
//   RecordPass               respond() over consecutive reference places, per presentation
//   Sad                      the SAD baseline over the whole test block (queries x references)
// A synaptic event is one input spike reaching one excitatory neuron (the dense plastic
// projection); a neuron-step is one neuron, inputs included, advanced by one time step. Each
// benchmark reports the wall time of its timed loop and the process's CPU time over it (all
// threads); rates and ns per event are given for both (*_cpu for CPU time).
//
// Options, after the Google Benchmark flags (each may also come from the environment variable):
//   --protocol=FILE        NEUROSHARD_BENCH_PROTOCOL   default configs/nordland-sw.toml
//   --experts=DIR          NEUROSHARD_BENCH_EXPERTS    trained experts (expert-NNNN.nsx as the vpr
//                          pipeline saves them); a randomly initialised expert stands in for
//                          every file that is missing
//   --place=K              protocol place shown in the single-expert presentations (default 0)
//   --presentations=N      timed presentations per single-expert benchmark (default 20)
//   --warmup=N             untimed presentations before them (default 2)
//   --threads=N            workers of the ensemble query and SAD (default 2)
//   --ensemble-experts=N   experts in the ensemble query (default: every test block)
//   --queries=N            timed ensemble queries (default 3, after one untimed)
//   --record-places=N      places per record pass (default 25)
//   --batch=N              queries per batch of EnsembleBatchMeanDrive (default 100)
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <neuroshard/core/simulator.hpp>
#include <neuroshard/ensemble/fusion.hpp>
#include <neuroshard/ensemble/model_file.hpp>
#include <neuroshard/ensemble/responses.hpp>
#include <neuroshard/ensemble/sad.hpp>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <numeric>
#include <string>
#include <string_view>

#include "protocol_places.hpp"

namespace {

using namespace neuroshard;
using namespace neuroshard::ensemble;
namespace fs = std::filesystem;

struct Options {
  fs::path protocol = fs::path(NEUROSHARD_SOURCE_DIR) / "configs" / "nordland-sw.toml";
  fs::path experts;
  std::size_t place = 0;
  std::size_t presentations = 20;
  std::size_t warmup = 2;
  unsigned threads = 2;
  std::size_t ensemble_experts = 0;  // 0: every test block
  std::size_t queries = 3;
  std::size_t record_places = 25;
  std::size_t batch = 100;
};

std::size_t parse_count(std::string_view name, std::string_view text) {
  std::size_t value = 0;
  try {
    std::size_t used = 0;
    value = std::stoul(std::string(text), &used);
    if (used != text.size()) throw std::invalid_argument("trailing characters");
  } catch (const std::exception&) {
    fail_parameter("--{} expects a non-negative integer, got '{}'", name, text);
  }
  return value;
}

Options parse_options(int argc, char** argv) {
  Options o;
  if (const char* env = std::getenv("NEUROSHARD_BENCH_PROTOCOL")) o.protocol = env;
  if (const char* env = std::getenv("NEUROSHARD_BENCH_EXPERTS")) o.experts = env;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    const auto eq = arg.find('=');
    if (!arg.starts_with("--") || eq == std::string_view::npos)
      fail_parameter("unknown argument '{}': options are written --name=value", arg);
    const std::string_view name = arg.substr(2, eq - 2), value = arg.substr(eq + 1);
    if (name == "protocol") o.protocol = value;
    else if (name == "experts") o.experts = value;
    else if (name == "place") o.place = parse_count(name, value);
    else if (name == "presentations") o.presentations = parse_count(name, value);
    else if (name == "warmup") o.warmup = parse_count(name, value);
    else if (name == "threads") o.threads = static_cast<unsigned>(parse_count(name, value));
    else if (name == "ensemble-experts") o.ensemble_experts = parse_count(name, value);
    else if (name == "queries") o.queries = parse_count(name, value);
    else if (name == "record-places") o.record_places = parse_count(name, value);
    else if (name == "batch") o.batch = parse_count(name, value);
    else fail_parameter("unknown option --{}", name);
  }
  if (o.presentations == 0 || o.queries == 0 || o.record_places == 0 || o.batch == 0)
    fail_parameter("--presentations, --queries, --record-places and --batch must be > 0");
  return o;
}

// What the benchmarks share: options, images and the test block's experts.
struct Setup {
  Options options;
  bench::ProtocolPlaces places;
  std::vector<ExpertModel> test_experts;  // as trained (or initialised), one per test block
  std::vector<bool> trained;              // per test expert: read from a file
  std::size_t trained_experts() const { return static_cast<std::size_t>(std::count(trained.begin(), trained.end(), true)); }
};
const Setup* setup = nullptr;

// The test block's experts: read from the folder where a file exists, randomly initialised (as
// training would start them) otherwise. The input spikes, most of an expert's work, do not
// depend on training; its excitatory spikes do, and trained experts give the real count.
void load_test_experts(Setup& s) {
  const ProtocolConfig& c = s.places.config;
  const auto blocks = s.places.test_blocks();
  const std::size_t n = s.options.ensemble_experts == 0 ? blocks.size() : std::min(s.options.ensemble_experts, blocks.size());
  const std::size_t first_index = s.places.calibration_block_count();
  s.test_experts.resize(n);
  s.trained.assign(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t index = first_index + i;
    const fs::path file = s.options.experts / fmt::format("expert-{:04d}.nsx", index);
    if (!s.options.experts.empty() && fs::exists(file)) {
      s.test_experts[i] = load_expert(file, c.expert.training_hash());
      s.trained[i] = true;
    } else {
      s.test_experts[i] = initial_expert(c.expert, c.seed, index, blocks[i].first, blocks[i].size());
    }
  }
}

// Wall time, and the process's CPU time summed over its threads (std::clock, the timer Brian2's
// C++ standalone runs use without OpenMP), since construction. On a busy machine the two differ
// by the time the threads waited for a core.
class Stopwatch {
 public:
  double wall_s() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_).count(); }
  double cpu_s() const { return static_cast<double>(std::clock() - cpu_) / CLOCKS_PER_SEC; }

 private:
  std::chrono::steady_clock::time_point wall_ = std::chrono::steady_clock::now();
  std::clock_t cpu_ = std::clock();
};

std::uint64_t total_spikes(std::span<const std::uint32_t> counts) {
  return std::accumulate(counts.begin(), counts.end(), std::uint64_t{0});
}

// Neurons (inputs included) times time steps of one presentation. A mean-drive presentation
// advances the excitatory and inhibitory neurons only, on the query's step, and has no rest.
double neuron_steps_per_presentation(const ExpertConfig& c) {
  if (c.query.mode == QueryMode::MeanDrive)
    return static_cast<double>(2 * c.excitatory) * std::round(c.query.stimulus_ms / c.query.dt_ms);
  const double steps = std::round((c.stimulus_ms + c.rest_ms) / c.dt_ms);
  return static_cast<double>(c.inputs + 2 * c.excitatory) * steps;
}

// What a timed loop did, summed over its iterations.
struct Work {
  double wall_s = 0;
  double cpu_s = 0;
  double presentations = 0;  // expert presentations (an ensemble query is one per expert)
  double events = 0;         // synaptic events
  double exc_spikes = 0;
};

void report(benchmark::State& state, const Work& w, const ExpertConfig& c) {
  const double iterations = static_cast<double>(state.iterations());
  state.counters["wall_ms"] = 1e3 * w.wall_s / iterations;
  state.counters["cpu_ms"] = 1e3 * w.cpu_s / iterations;
  state.counters["presentations"] = w.presentations / iterations;
  state.counters["presentation_ms"] = 1e3 * w.wall_s / w.presentations;
  state.counters["presentation_cpu_ms"] = 1e3 * w.cpu_s / w.presentations;
  state.counters["events_per_presentation"] = w.events / w.presentations;
  state.counters["input_spikes_per_presentation"] = w.events / w.presentations / static_cast<double>(c.excitatory);
  state.counters["exc_spikes_per_presentation"] = w.exc_spikes / w.presentations;
  state.counters["events_per_s"] = w.events / w.wall_s;
  state.counters["events_per_s_cpu"] = w.events / w.cpu_s;
  state.counters["ns_per_event"] = w.events > 0 ? 1e9 * w.wall_s / w.events : 0.0;
  state.counters["ns_per_event_cpu"] = w.events > 0 ? 1e9 * w.cpu_s / w.events : 0.0;
  state.counters["neuron_steps_per_s"] = neuron_steps_per_presentation(c) * w.presentations / w.wall_s;
  state.counters["neuron_steps_per_s_cpu"] = neuron_steps_per_presentation(c) * w.presentations / w.cpu_s;
}

const PlaceImage& single_expert_image() { return setup->places.references[setup->options.place]; }

// Times presentations of one image to `network`, after `warmup` untimed ones.
Work time_presentations(benchmark::State& state, ExpertNetwork& network, bool learning) {
  const PlaceImage& image = single_expert_image();
  for (std::size_t k = 0; k < setup->options.warmup; ++k) network.present(image, learning);
  Work w;
  const std::uint64_t events0 = network.synaptic_events();
  const Stopwatch clock;
  for (auto _ : state) w.exc_spikes += static_cast<double>(total_spikes(network.present(image, learning)));
  w.wall_s = clock.wall_s();
  w.cpu_s = clock.cpu_s();
  w.presentations = static_cast<double>(state.iterations());
  w.events = static_cast<double>(network.synaptic_events() - events0);
  return w;
}

ExpertModel single_expert() {
  const ProtocolConfig& c = setup->places.config;
  return initial_expert(c.expert, c.seed, 0, setup->options.place, 1);
}

void BM_ExpertTrainPresentation(benchmark::State& state) {
  const ExpertConfig& c = setup->places.config.expert;
  ExpertNetwork network(c, single_expert(), Pass::Train);
  report(state, time_presentations(state, network, true), c);
}

void BM_ExpertTestPresentation(benchmark::State& state) {
  // The expert is first trained on the image for as many presentations as the training
  // benchmark shows it, so that the test sees the weights and thresholds those leave.
  const ExpertConfig& c = setup->places.config.expert;
  ExpertModel model = single_expert();
  {
    ExpertNetwork training(c, model, Pass::Train);
    for (std::size_t k = 0; k < setup->options.warmup + setup->options.presentations; ++k)
      training.present(single_expert_image(), true);
    model.weights = training.weights();
    model.theta_mv = training.theta_mv();
  }
  ExpertNetwork network(c, test_time_model(c, model), Pass::Query);
  report(state, time_presentations(state, network, false), c);
}

void BM_EnsembleQuery(benchmark::State& state, QueryMode mode) {
  const ProtocolConfig& pc = setup->places.config;
  ExpertConfig c = pc.expert;  // the networks keep a reference: it outlives them
  c.query.mode = mode;
  const unsigned threads = setup->options.threads;
  const std::size_t n = setup->test_experts.size();
  std::vector<ExpertModel> models(n);
  std::vector<std::unique_ptr<ExpertNetwork>> networks(n);
  parallel_for(n, threads, [&](std::size_t i) {
    models[i] = test_time_model(c, setup->test_experts[i]);
    networks[i] = std::make_unique<ExpertNetwork>(c, models[i], Pass::Query);
  });
  // One query row per expert. Without a record pass no neuron is known to be hyperactive, so
  // the fusion keeps them all (theta_h = 0), which costs the same as any other theta_h.
  std::vector<SpikeCounts> counts(n, SpikeCounts::Zero(1, static_cast<Eigen::Index>(c.excitatory)));
  const std::vector<std::uint32_t> no_activity(c.excitatory, 0);
  std::vector<ExpertAnswers> answers;
  for (std::size_t i = 0; i < n; ++i) answers.push_back({&models[i], &counts[i], no_activity});
  std::vector<std::uint64_t> spikes(n, 0);

  auto present_to_all = [&](const PlaceImage& query) {
    parallel_for(n, threads, [&](std::size_t i) {
      const auto answer = networks[i]->present(query, false);
      spikes[i] += total_spikes(answer);
      for (std::size_t e = 0; e < answer.size(); ++e)
        counts[i](0, static_cast<Eigen::Index>(e)) =
            static_cast<std::uint16_t>(std::min<std::uint32_t>(answer[e], std::numeric_limits<std::uint16_t>::max()));
    });
  };
  auto events_so_far = [&] {
    std::uint64_t sum = 0;
    for (const auto& network : networks) sum += network->synaptic_events();
    return sum;
  };

  present_to_all(setup->places.queries[pc.test.first]);  // a fresh network's first answer is synchronous: not timed
  std::fill(spikes.begin(), spikes.end(), 0);
  const std::uint64_t events0 = events_so_far();
  std::size_t next = 1;
  double fusion_s = 0;
  const Stopwatch clock;
  for (auto _ : state) {
    const PlaceImage& query = setup->places.queries[pc.test.first + next++ % pc.test.size()];
    present_to_all(query);
    const Stopwatch fusion;
    FusedScores fused = fuse(answers, pc.test.first, pc.test.size(), 0);
    fusion_s += fusion.wall_s();
    benchmark::DoNotOptimize(fused.scores.data());
  }
  Work w;
  w.wall_s = clock.wall_s();
  w.cpu_s = clock.cpu_s();
  w.presentations = static_cast<double>(n * state.iterations());
  w.events = static_cast<double>(events_so_far() - events0);
  w.exc_spikes = static_cast<double>(std::accumulate(spikes.begin(), spikes.end(), std::uint64_t{0}));
  report(state, w, c);
  state.counters["experts"] = static_cast<double>(n);
  state.counters["trained_experts"] = static_cast<double>(setup->trained_experts());
  state.counters["threads"] = threads;
  state.counters["fusion_ms"] = 1e3 * fusion_s / static_cast<double>(state.iterations());
}

void BM_EnsembleBatchMeanDrive(benchmark::State& state) {
  const ProtocolConfig& pc = setup->places.config;
  ExpertConfig c = pc.expert;  // the networks keep a reference: it outlives them
  c.query.mode = QueryMode::MeanDrive;
  const unsigned threads = setup->options.threads;
  const std::size_t n = setup->test_experts.size(), batch = std::min(setup->options.batch, pc.test.size());
  std::vector<ExpertModel> models(n);
  std::vector<std::unique_ptr<ExpertNetwork>> networks(n);
  parallel_for(n, threads, [&](std::size_t i) {
    models[i] = test_time_model(c, setup->test_experts[i]);
    networks[i] = std::make_unique<ExpertNetwork>(c, models[i], Pass::Query);
  });
  std::vector<SpikeCounts> counts(n, SpikeCounts::Zero(static_cast<Eigen::Index>(batch), static_cast<Eigen::Index>(c.excitatory)));
  const std::vector<std::uint32_t> no_activity(c.excitatory, 0);
  std::vector<ExpertAnswers> answers;
  for (std::size_t i = 0; i < n; ++i) answers.push_back({&models[i], &counts[i], no_activity});
  std::vector<std::uint64_t> spikes(n, 0);
  std::size_t first = 0;  // of the batch, in the test block
  const Stopwatch clock;
  for (auto _ : state) {
    parallel_for(n, threads, [&](std::size_t i) {
      for (std::size_t q = 0; q < batch; ++q) {
        const auto answer = networks[i]->present(setup->places.queries[pc.test.first + (first + q) % pc.test.size()], false);
        spikes[i] += total_spikes(answer);
        for (std::size_t e = 0; e < answer.size(); ++e)
          counts[i](static_cast<Eigen::Index>(q), static_cast<Eigen::Index>(e)) =
              static_cast<std::uint16_t>(std::min<std::uint32_t>(answer[e], std::numeric_limits<std::uint16_t>::max()));
      }
    });
    FusedScores fused = fuse(answers, pc.test.first, pc.test.size(), 0);
    benchmark::DoNotOptimize(fused.scores.data());
    first += batch;
  }
  Work w;
  w.wall_s = clock.wall_s();
  w.cpu_s = clock.cpu_s();
  w.presentations = static_cast<double>(n * batch * state.iterations());
  w.exc_spikes = static_cast<double>(std::accumulate(spikes.begin(), spikes.end(), std::uint64_t{0}));
  report(state, w, c);
  const double queries = static_cast<double>(batch * state.iterations());
  state.counters["experts"] = static_cast<double>(n);
  state.counters["batch"] = static_cast<double>(batch);
  state.counters["threads"] = threads;
  state.counters["query_ms"] = 1e3 * w.wall_s / queries;
  state.counters["query_cpu_ms"] = 1e3 * w.cpu_s / queries;
  state.counters["queries_per_s"] = queries / w.wall_s;
}

void BM_RecordPass(benchmark::State& state) {
  // respond() as the record stage calls it: the first test expert, learning off, shown
  // consecutive reference places from the start of the test block (the network is built and
  // settles inside the call, as in every pass).
  const ProtocolConfig& pc = setup->places.config;
  const ExpertConfig& c = pc.expert;
  const ExpertModel& model = setup->test_experts.front();
  const std::size_t places = std::min(setup->options.record_places, pc.test.size());
  const std::span<const PlaceImage> images = std::span(setup->places.references).subspan(pc.test.first, places);
  SpikeCounts counts;
  const Stopwatch clock;
  for (auto _ : state) {
    counts = respond(c, model, images, Pass::Record).counts;
    benchmark::DoNotOptimize(counts.data());
  }
  Work w;
  w.wall_s = clock.wall_s();
  w.cpu_s = clock.cpu_s();
  // respond() does not expose its network: an identical pass (same keys, so the same spikes)
  // counts the synaptic events, untimed, and confirms it answered exactly as respond() did.
  ExpertNetwork replay(c, test_time_model(c, model), Pass::Record);
  for (std::size_t q = 0; q < images.size(); ++q) {
    const auto answer = replay.present(images[q], false);
    for (std::size_t e = 0; e < answer.size(); ++e)
      if (std::min<std::uint32_t>(answer[e], std::numeric_limits<std::uint16_t>::max()) !=
          counts(static_cast<Eigen::Index>(q), static_cast<Eigen::Index>(e))) {
        state.SkipWithError("the replayed record pass answered differently from respond()");
        return;
      }
  }
  const double passes = static_cast<double>(state.iterations());
  w.presentations = passes * static_cast<double>(places);
  w.events = passes * static_cast<double>(replay.synaptic_events());
  w.exc_spikes = passes * counts.cast<double>().sum();
  report(state, w, c);
  state.counters["trained_expert"] = setup->trained.front() ? 1 : 0;
}

void BM_Sad(benchmark::State& state) {
  const ProtocolConfig& pc = setup->places.config;
  const auto first = static_cast<std::ptrdiff_t>(pc.test.first), last = static_cast<std::ptrdiff_t>(pc.test.last);
  const std::vector<PlaceImage> references(setup->places.references.begin() + first, setup->places.references.begin() + last);
  const std::vector<PlaceImage> queries(setup->places.queries.begin() + first, setup->places.queries.begin() + last);
  const Stopwatch clock;
  for (auto _ : state) {
    const Eigen::MatrixXd scores = sad_scores(references, queries, setup->options.threads);
    benchmark::DoNotOptimize(scores.data());
  }
  const double wall = clock.wall_s(), cpu = clock.cpu_s(), iterations = static_cast<double>(state.iterations());
  const double pairs = static_cast<double>(references.size() * queries.size());
  state.counters["wall_ms"] = 1e3 * wall / iterations;
  state.counters["cpu_ms"] = 1e3 * cpu / iterations;
  state.counters["references"] = static_cast<double>(references.size());
  state.counters["queries"] = static_cast<double>(queries.size());
  state.counters["pairs_per_s"] = pairs * iterations / wall;
  state.counters["ns_per_pair"] = 1e9 * wall / (pairs * iterations);
  state.counters["pixel_differences_per_s"] = pairs * static_cast<double>(kPlaceSide * kPlaceSide) * iterations / wall;
  state.counters["threads"] = setup->options.threads;
}

double mean_pixel(const PlaceImage& image) {
  return std::accumulate(image.begin(), image.end(), 0.0) / static_cast<double>(image.size());
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  Setup s;
  try {
    s.options = parse_options(argc, argv);
    s.places = bench::load_protocol_places(s.options.protocol, s.options.threads);
    if (s.options.place >= s.places.names.size())
      fail_parameter("--place={} but the protocol has {} places", s.options.place, s.places.names.size());
    load_test_experts(s);
  } catch (const std::exception& e) {
    std::cerr << "ensemble_bench: " << e.what() << '\n';
    return 2;
  }
  setup = &s;
  const Options& o = s.options;
  const ProtocolConfig& pc = s.places.config;
  benchmark::AddCustomContext("protocol", fs::absolute(o.protocol).lexically_normal().string());
  benchmark::AddCustomContext("data_root", fs::absolute(pc.data_root).lexically_normal().string());
  auto resolved = [&](const fs::path& p) {
    return fs::absolute(p.is_absolute() ? p : pc.data_root / p).lexically_normal().string();
  };
  benchmark::AddCustomContext("reference_folder", resolved(pc.references.front().folder));
  benchmark::AddCustomContext("query_folder", resolved(pc.query.folder));
  benchmark::AddCustomContext("frame_filter", pc.frame_filter ? resolved(*pc.frame_filter) : std::string{});
  benchmark::AddCustomContext("place", std::to_string(o.place));
  benchmark::AddCustomContext("place_frame", s.places.names[o.place]);
  benchmark::AddCustomContext("place_mean_pixel", fmt::format("{:.4f}", mean_pixel(s.places.references[o.place])));
  benchmark::AddCustomContext("experts_folder", o.experts.string());
  benchmark::AddCustomContext("trained_experts", fmt::format("{} of {}", s.trained_experts(), s.test_experts.size()));
  benchmark::AddCustomContext("threads", std::to_string(o.threads));
  benchmark::AddCustomContext("presentation_ms_of_network",
                              fmt::format("{} + {}", pc.expert.stimulus_ms, pc.expert.rest_ms));
  benchmark::AddCustomContext("mean_drive_presentation_ms_of_network",
                              fmt::format("{} at dt {} ms", pc.expert.query.stimulus_ms, pc.expert.query.dt_ms));

  const auto presentations = static_cast<benchmark::IterationCount>(o.presentations);
  benchmark::RegisterBenchmark("ExpertTrainPresentation", BM_ExpertTrainPresentation)
      ->Iterations(presentations)->Unit(benchmark::kMillisecond)->UseRealTime();
  benchmark::RegisterBenchmark("ExpertTestPresentation", BM_ExpertTestPresentation)
      ->Iterations(presentations)->Unit(benchmark::kMillisecond)->UseRealTime();
  benchmark::RegisterBenchmark("EnsembleQuery", BM_EnsembleQuery, QueryMode::Exact)
      ->Iterations(static_cast<benchmark::IterationCount>(o.queries))->Unit(benchmark::kMillisecond)->UseRealTime();
  // Each mean-drive query is cheap: more of them, for a stable figure.
  benchmark::RegisterBenchmark("EnsembleQueryMeanDrive", BM_EnsembleQuery, QueryMode::MeanDrive)
      ->Iterations(static_cast<benchmark::IterationCount>(20 * o.queries))->Unit(benchmark::kMillisecond)->UseRealTime();
  benchmark::RegisterBenchmark("EnsembleBatchMeanDrive", BM_EnsembleBatchMeanDrive)
      ->Iterations(static_cast<benchmark::IterationCount>(o.queries))->Unit(benchmark::kMillisecond)->UseRealTime();
  benchmark::RegisterBenchmark("RecordPass", BM_RecordPass)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
  benchmark::RegisterBenchmark("Sad", BM_Sad)->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
