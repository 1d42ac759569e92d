#include "hw_command.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <optional>

#include "neuroshard/ensemble/atomic_file.hpp"
#include "neuroshard/ensemble/data_error.hpp"
#include "neuroshard/ensemble/pipeline.hpp"
#include "neuroshard/ensemble/protocol_config.hpp"
#include "neuroshard/ensemble/report.hpp"
#include "neuroshard/ensemble/result_file.hpp"
#include "neuroshard/hw/compile.hpp"
#include "neuroshard/hw/resource_profile.hpp"
#include "command_setup.hpp"
#include "hardware_comparison.hpp"

namespace neuroshard::tools {

namespace {

namespace fs = std::filesystem;

struct HwOptions : CommonOptions {
  std::string experts, model;
  std::string profile = "loihi1";
  int weight_bits = 8;
  hw::ThresholdPolicy thresholds = hw::ThresholdPolicy::Cluster;
  hw::PlacementStrategy placement = hw::PlacementStrategy::Greedy;
  std::size_t energy_queries = 100;
  bool with_current = false;
  bool noise_floor = false;
  bool mapped_current = true;
};

// A built-in profile by name, or a profile file.
hw::ResourceProfile resolve_profile(const std::string& name_or_file) {
  if (fs::is_regular_file(name_or_file)) return hw::load_profile(name_or_file);
  return hw::builtin_profile(name_or_file);
}

hw::CompileOptions compile_options(const HwOptions& options) {
  hw::CompileOptions c;
  c.quantiser.weight_bits = options.weight_bits;
  c.quantiser.thresholds = options.thresholds;
  c.allocation.thresholds = options.thresholds;
  c.allocation.placement = options.placement;
  return c;
}

ensemble::ProtocolConfig protocol_config(const HwOptions& options) {
  return load_command_config(config_path(options.config), options.data_root, options.threads);
}

void write_hardware_report(const hw::HardwareReport& report, const fs::path& folder) {
  fs::create_directories(folder);
  ensemble::write_file_atomically(folder / "hardware_report.json", report.to_json().dump(2) + "\n");
  ensemble::write_file_atomically(folder / "hardware_report.txt", report.to_table());
}

void run_compile(const HwOptions& options) {
  const ensemble::ProtocolConfig config = protocol_config(options);
  const hw::ResourceProfile profile = resolve_profile(options.profile);
  const fs::path out = options.out.empty() ? fs::path("neuroshard-out") / "hardware" : fs::path(options.out);
  std::vector<hw::NamedExpert> networks;
  for (const auto& expert : load_expert_folder(options.model, config.expert))
    networks.push_back(hardware_expert(config.expert, expert));
  spdlog::info("compiling {} experts from {} for {}", networks.size(), options.model, profile.name);
  const hw::HardwareReport report = hw::compile(networks, profile, compile_options(options));
  write_hardware_report(report, out);
  std::cout << report.to_table();
  std::cout << fmt::format("hardware report in {}\n", (out / "hardware_report.json").string());
}

void run_compare(const HwOptions& options) {
  const ensemble::ProtocolConfig config = protocol_config(options);
  // Both backends are driven by the same input spikes: a query mode without them cannot be compared.
  if (config.expert.query.mode != ensemble::QueryMode::Exact)
    ensemble::fail_data("{}: variants.query_mode is '{}'; hw compare drives both backends with the same input spikes "
                        "and needs 'exact'",
                        config.file.empty() ? "the built-in configuration" : config.file.string(),
                        ensemble::to_string(config.expert.query.mode));
  // The emulated cores report spike counts per presentation, not first-spike steps.
  if (config.fusion == ensemble::FusionRule::FirstSpike)
    ensemble::fail_data("{}: regularisation.fusion is 'first-spike'; hw compare scores the backends' spike counts and "
                        "needs a count rule ('mean-count', 'inverse-activity' or 'per-expert-normalised')",
                        config.file.empty() ? "the built-in configuration" : config.file.string());
  const hw::ResourceProfile profile = resolve_profile(options.profile);
  if (!options.mapped_current && !profile.neurons.programmable_neurons)
    fail_parameter("hw compare: --no-mapped-current leaves profile '{}' no fixed-point form: it has no programmable "
                   "neurons to run the conductance program on", profile.name);
  const fs::path out = options.out.empty() ? fs::path("neuroshard-out") / config.protocol : fs::path(options.out);
  // What an earlier run wrote would pass for this run's results if this one fails or is interrupted.
  ensemble::remove_report(out, "_fixed");
  for (const fs::path& stale : {out / "hardware_comparison.json", out / "hardware_comparison.txt",
                                out / "hardware" / "hardware_report.json", out / "hardware" / "hardware_report.txt"})
    fs::remove(stale);
  InterruptibleRun interruptible(!options.no_progress, out);
  ensemble::VprPipeline pipeline(config, out, interruptible.progress(), options.experts);
  ComparisonOptions comparison_options;
  comparison_options.backends = {hw::Backend::FloatConductance};
  if (options.with_current) comparison_options.backends.push_back(hw::Backend::FloatCurrent);
  if (options.mapped_current) comparison_options.backends.push_back(hw::Backend::FixedCurrent);
  if (profile.neurons.programmable_neurons) {
    // Programmable neurons run the conductance equations themselves: no mapping, the faithful form.
    comparison_options.backends.push_back(hw::Backend::FixedConductance);
    comparison_options.priced = hw::Backend::FixedConductance;
  }
  comparison_options.noise_floor = options.noise_floor;
  comparison_options.energy_queries = options.energy_queries;
  comparison_options.threads = config.threads;
  comparison_options.counts_folder = out / "counts";
  ensemble::SimilarityFiles similarity(out, "_fixed");
  comparison_options.similarity = &similarity;
  comparison_options.progress = [progress = interruptible.progress()](std::size_t done, std::size_t total) {
    progress("hardware queries", done, total);
  };
  std::optional<HardwareComparison> comparison;
  interruptible.run([&] {
    // The float ensemble's stages, where not done yet: the same experts, mask and theta_h serve both.
    if (!fs::exists(out / "calibration.json")) {
      pipeline.train();
      pipeline.record();
      pipeline.calibrate();
    }
    comparison = compare_backends(pipeline, profile, compile_options(options), comparison_options);
  });
  write_hardware_report(comparison->report, out / "hardware");
  ensemble::write_file_atomically(out / "hardware_comparison.json", comparison->to_json().dump(2) + "\n");
  ensemble::write_file_atomically(out / "hardware_comparison.txt", comparison->to_table());
  // Last, as results.json is: results_fixed.json, written after its table and curves, says the run is complete.
  ensemble::write_report(out, comparison->results(), "_fixed");
  std::cout << comparison->to_table();
  std::cout << fmt::format("theta_h = {} (chosen on the calibration block, float); results in {}\n",
                           comparison->theta_h, (out / "results_fixed.json").string());
}

void add_hardware_options(CLI::App* command, HwOptions& options) {
  command->add_option("--profile", options.profile, "Resource profile: a built-in name (loihi1, loihi2) or a profile file")
      ->capture_default_str();
  // Loihi's weight mantissas are 8 bits: fewer drop low bits, more cannot be stored.
  command->add_option("--weight-bits", options.weight_bits, "Bits per synaptic weight")->check(CLI::Range(1, 8))
      ->capture_default_str();
  const std::map<std::string, hw::ThresholdPolicy> thresholds{{"cluster", hw::ThresholdPolicy::Cluster},
                                                              {"split-cores", hw::ThresholdPolicy::SplitCores}};
  command->add_option("--thresholds", options.thresholds,
                      "When a core cannot hold every neuron's threshold: cluster them, or split the population over more cores")
      ->transform(CLI::CheckedTransformer(thresholds, CLI::ignore_case));
  const std::map<std::string, hw::PlacementStrategy> placements{{"greedy", hw::PlacementStrategy::Greedy},
                                                                {"traffic-aware", hw::PlacementStrategy::TrafficAware}};
  command->add_option("--placement", options.placement, "Placement of cores on chips")
      ->transform(CLI::CheckedTransformer(placements, CLI::ignore_case));
}

// The configuration the experts were trained with says their sizes and constants.
constexpr const char* kHardwareConfigHelp =
    "Protocol configuration (.toml or .json) the experts were trained with; default: the embedded data set";

}  // namespace

void add_hw_command(CLI::App& app, bool& verbose) {
  auto* hw = app.add_subcommand("hw", "Hardware: compile experts to neuromorphic cores, compare float with fixed point");
  hw->require_subcommand(1);
  auto options = std::make_shared<HwOptions>();

  auto* compile = hw->add_subcommand("compile", "Map, quantise and allocate trained experts; write the hardware report");
  compile->add_option("--model", options->model, "Folder of trained experts (expert-NNNN.nsx)")
      ->required()
      ->check(CLI::ExistingDirectory);
  add_common_options(compile, *options, verbose,
                     {.config = kHardwareConfigHelp,
                      .out = "Output folder (default: neuroshard-out/hardware)",
                      .threads = "Worker threads (taken as by every command; compiling runs on one)",
                      .progress = "No progress reports (taken as by every command; compiling shows none)"});
  add_hardware_options(compile, *options);
  compile->callback([options] { run_compile(*options); });

  auto* compare = hw->add_subcommand(
      "compare", "Answer the protocol's test queries with the float and the fixed-point experts; write results_fixed.json");
  add_common_options(compare, *options, verbose,
                     {.config = kHardwareConfigHelp,
                      .out = "Output folder of the protocol's run (default: neuroshard-out/<protocol>)"});
  compare->add_option("--experts", options->experts, "Folder of trained experts (default: OUT/experts)");
  compare->add_option("--energy-queries", options->energy_queries,
                      "Queries run once more with every operation counted, for energy and time (0: none)")
      ->check(CLI::Range(0, std::numeric_limits<int>::max()))  // checked as int: "-5" would wrap as a size_t
      ->capture_default_str();
  compare->add_flag("--with-current", options->with_current,
                    "Also the float current-based model: the mapping's effect apart from quantisation's");
  compare->add_flag("--noise-floor", options->noise_floor,
                    "Also the float model on a second draw of the input spikes: the agreement to read the others against");
  compare->add_flag("!--no-mapped-current", options->mapped_current,
                    "On a profile with programmable neurons, only the conductance program: leave out the mapped "
                    "current-based form");
  add_hardware_options(compare, *options);
  compare->callback([options] { run_compare(*options); });
}

}  // namespace neuroshard::tools
