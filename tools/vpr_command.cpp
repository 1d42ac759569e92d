#include "vpr_command.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <exception>
#include <filesystem>
#include <iostream>
#include <memory>
#include <thread>

#include "neuroshard/ensemble/communicator.hpp"
#include "neuroshard/ensemble/pipeline.hpp"
#include "neuroshard/ensemble/protocol_config.hpp"
#include "neuroshard/ensemble/report.hpp"
#include "neuroshard/ensemble/vpr_bench.hpp"
#include "command_setup.hpp"
#include "interrupt.hpp"
#include "one_line.hpp"

namespace neuroshard::tools {

namespace {

namespace fs = std::filesystem;

struct VprOptions : CommonOptions {
  std::string vpr_bench;  // a VPR-Bench folder instead of a configuration
  std::string experts;
  std::string query_mode;  // "" keeps the configuration's
};

// Runs one stage of one configuration; on rank 0 returns the results of an evaluation.
std::vector<ensemble::MethodResult> run_stage_on(const ensemble::Communicator& world, const std::string& stage,
                                                 const VprOptions& options, bool print = true) {
  const fs::path config_file = options.vpr_bench.empty() ? config_path(options.config) : recommended_config_path();
  ensemble::ProtocolConfig config = load_command_config(config_file, options.data_root, options.threads);
  if (!options.vpr_bench.empty()) {
    // The recommended method on the folder's places; the image lists it reads go to OUT.
    const ensemble::VprBenchFolder folder = ensemble::open_vpr_bench(options.vpr_bench);
    const fs::path out = options.out.empty() ? fs::path("neuroshard-out") / ensemble::vpr_bench_protocol_name(folder)
                                             : fs::path(options.out);
    config = ensemble::vpr_bench_protocol(folder, std::move(config), out / "vpr-bench");
    spdlog::info("VPR-Bench folder {}: {} places, calibration places 0..{}, test places {}..{}", options.vpr_bench,
                 folder.references.size(), config.calibration.last - 1, config.test.first, config.test.last - 1);
  }
  if (options.query_mode == "exact") config.expert.query.mode = ensemble::QueryMode::Exact;
  if (options.query_mode == "mean-drive") config.expert.query.mode = ensemble::QueryMode::MeanDrive;
  // Ranks sharing a machine share its cores, unless told otherwise.
  if (options.threads < 0 && config.threads == 0 && world.size() > 1)
    config.threads = std::max(1u, std::thread::hardware_concurrency() / unsigned(ensemble::processes_on_this_node()));
  const fs::path out = options.out.empty() ? fs::path("neuroshard-out") / config.protocol : fs::path(options.out);
  spdlog::info("protocol '{}' from {}, data under {}, output in {}", config.protocol, config_file.string(),
               config.data_root.string(), out.string());
  if (world.size() > 1)
    spdlog::info("{} ranks, {} threads each ({})", world.size(), config.threads == 0 ? std::thread::hardware_concurrency() : config.threads,
                 "the progress bar shows rank 0's experts");
  InterruptibleRun interruptible(!options.no_progress && world.is_root(), out);
  ensemble::VprPipeline pipeline(config, out, interruptible.progress(), options.experts, world);
  interruptible.run([&] {
    if (stage == "run") pipeline.run();
    if (stage == "train") pipeline.train();
    if (stage == "record") pipeline.record();
    if (stage == "calibrate") pipeline.calibrate();
    if (stage == "evaluate") pipeline.evaluate();
  });
  if (print && world.is_root() && (stage == "run" || stage == "evaluate")) {
    std::cout << ensemble::comparison_table(pipeline.results());
    const bool scaled = config.theta_h_transfer == ensemble::ProtocolConfig::ThetaHTransfer::PerRecordedPlace;
    std::cout << fmt::format("theta_h = {} (chosen on the calibration block{}); results in {}\n", pipeline.theta_h(),
                             scaled ? ", then scaled per recorded place" : "", (out / "results.json").string());
  }
  return world.is_root() ? pipeline.results() : std::vector<ensemble::MethodResult>{};
}

// The main job (`vpr run` without --config): the embedded data set with the faithful reference
// method and with the recommended one (configs/recommended/ beside the default configuration),
// then one table of their single-query and L = 10 rows side by side.
void run_main_job(const ensemble::Communicator& world, const VprOptions& options) {
  const std::vector<ensemble::MethodResult> faithful = run_stage_on(world, "run", options, false);
  VprOptions recommended = options;
  const fs::path default_config = config_path("");
  recommended.config = recommended_config_path().string();
  const std::string faithful_out =
      options.out.empty()
          ? (fs::path("neuroshard-out") / load_command_config(default_config, options.data_root, options.threads).protocol)
                .string()
          : options.out;
  recommended.out = faithful_out + "-recommended";
  if (!options.experts.empty()) recommended.experts.clear();  // its experts are trained by another rule
  const std::vector<ensemble::MethodResult> best = run_stage_on(world, "run", recommended, false);
  if (!world.is_root()) return;
  std::vector<ensemble::MethodResult> rows;
  const auto shown = [](const ensemble::MethodResult& r) {
    return (r.sequence_length == 1 || r.sequence_length == 10) && r.method.find("[tolerance") == std::string::npos;
  };
  for (const auto& r : faithful)
    if (shown(r) && r.kind != "templates") rows.push_back(r);
  for (auto r : best)
    if (shown(r) && (r.kind == "ensemble" || (r.kind == "sad" && r.input != "plain"))) {
      // The recommended method's full name (every variant it uses) is in its results.json.
      if (r.kind == "ensemble")
        r.method = fmt::format("recommended ({}){}", r.regularised ? "regularised" : "hyperactive kept",
                               r.sequence_length > 1 ? fmt::format(" + sequence L={}", r.sequence_length) : "");
      rows.push_back(std::move(r));
    }
  std::cout << ensemble::comparison_table(rows);
  std::cout << fmt::format("faithful method: {}; recommended method: {} (every entry, the calibration and the curves "
                           "in their results.json)\n",
                           faithful_out, recommended.out);
}

// The stage on every process of the run. A failure on one rank ends them all: the others would
// wait for it forever in the next collective operation.
void run_stage(const std::string& stage, const VprOptions& options) {
  const std::unique_ptr<ensemble::Communicator> world = ensemble::open_world();
  if (world->size() > 1) {
    // Rank 0 speaks for the run; the others only warn and fail, saying who they are.
    if (!world->is_root()) spdlog::set_level(spdlog::level::warn);
    spdlog::set_pattern(fmt::format("[%H:%M:%S] %^%l%$ rank {}: %v", world->rank()));
  }
  try {
    if (stage == "run" && options.config.empty() && options.vpr_bench.empty())
      run_main_job(*world, options);
    else
      run_stage_on(*world, stage, options);
  } catch (const std::exception& e) {
    if (world->size() == 1) throw;
    const bool interrupted = dynamic_cast<const Interrupted*>(&e) != nullptr;
    std::cerr << fmt::format("neuroshard: {}rank {} of {}: {}\n", interrupted ? "" : "error: ", world->rank(),
                             world->size(), one_line(e.what()))
              << std::flush;
    world->abort(interrupted ? 130 : 1);
  }
}

}  // namespace

void add_vpr_command(CLI::App& app, bool& verbose) {
  auto* vpr = app.add_subcommand("vpr", "Place recognition with an ensemble of spiking experts");
  vpr->require_subcommand(0, 1);
  auto options = std::make_shared<VprOptions>();
  const std::pair<const char*, const char*> stages[] = {
      {"run", "All stages: train, record, calibrate, evaluate (default)"},
      {"train", "Train one expert per block of places (resumes from finished experts)"},
      {"record", "Show every expert every reference place of its block set"},
      {"calibrate", "Choose theta_h on the calibration block"},
      {"evaluate", "Answer the test queries, fuse, compare with the baselines, write results"}};
  auto add_options = [&](CLI::App* command) {
    const CommonOptionHandles common = add_common_options(
        command, *options, verbose, {.out = "Output folder (default: neuroshard-out/<protocol>)"});
    command->add_option("--vpr-bench", options->vpr_bench,
                        "A VPR-Bench folder (ref/, query/, ground_truth_new.npy): the recommended method on it, the "
                        "first 20 % of its places (a multiple of 25) the calibration block")
        ->check(CLI::ExistingDirectory)
        ->excludes(common.config)
        ->excludes(common.data_root);
    command->add_option("--experts", options->experts,
                        "Folder of trained experts (default: OUT/experts); experts trained once serve every test-time variant");
    command->add_option("--query-mode", options->query_mode,
                        "How record and query passes are simulated: exact (input spikes) or mean-drive (expected input "
                        "drive, fast); overrides variants.query_mode")
        ->check(CLI::IsMember({"exact", "mean-drive"}));
  };
  add_options(vpr);
  for (const auto& [name, help] : stages) {
    auto* command = vpr->add_subcommand(name, help);
    add_options(command);
    command->callback([options, stage = std::string(name)] { run_stage(stage, *options); });
  }
  vpr->callback([vpr, options] {
    if (vpr->get_subcommands().empty()) run_stage("run", *options);
  });
}

}  // namespace neuroshard::tools
