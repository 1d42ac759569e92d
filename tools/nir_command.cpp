// `neuroshard nir run` and `neuroshard nir export`: options and output; the work is in nir/.
#include "nir_command.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "command_setup.hpp"
#include "hardware_comparison.hpp"
#include "neuroshard/ensemble/atomic_file.hpp"
#include "neuroshard/ensemble/data_error.hpp"
#include "neuroshard/ensemble/model_file.hpp"
#include "neuroshard/hw/current_mapping.hpp"
#include "neuroshard/hw/resource_profile.hpp"
#include "neuroshard/nir/expert_export.hpp"
#include "neuroshard/nir/export.hpp"
#include "neuroshard/nir/graph.hpp"
#include "neuroshard/nir/lowering.hpp"
#include "neuroshard/nir/run.hpp"

namespace neuroshard::tools {

namespace {

namespace fs = std::filesystem;

struct NirRunOptions {
  std::string graph, input, out;
  std::optional<double> dt;
};

struct NirExportOptions {
  std::string spec, expert, config, out;
  std::string profile = "loihi1";
  std::string form = "current";
  double dt = 1e-3;
  bool drop_delays = false;
};

nlohmann::json read_json(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw ensemble::DataError(fmt::format("{}: cannot open", file));
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw ensemble::DataError(fmt::format("{}: not JSON: {}", file, e.what()));
  }
}

void run_graph(const NirRunOptions& options) {
  const nlohmann::json result = nir::run_nir(options.graph, read_json(options.input), options.dt);
  ensemble::write_file_atomically(options.out, result.dump() + "\n");
  for (const auto& [name, output] : result["outputs"].items())
    std::cout << fmt::format("{}: counts {}\n", name, output["counts"].dump());
  std::cout << fmt::format("{} steps of dt {}; results in {}\n", result["steps"].get<long>(), result["dt"].get<double>(),
                           options.out);
}

// --spec: a graph read into a spec and written back (its operator chains as Linear and Delay nodes).
void export_spec(const NirExportOptions& options) {
  const NetworkSpec spec = nir::load_nir(options.spec, options.dt);
  nir::write_nir(spec, options.out, {.drop_delays = options.drop_delays});
  std::cout << fmt::format("{} populations, {} projections written to {}\n", spec.populations.size(),
                           spec.projections.size(), options.out);
}

// --expert: the trained expert's current-based form, at the profile's hardware step.
void export_expert(const NirExportOptions& options) {
  const ensemble::ProtocolConfig config = load_command_config(config_path(options.config), "", -1);
  const ensemble::ExpertModel model = ensemble::load_expert(options.expert, config.expert.training_hash());
  const hw::ResourceProfile profile =
      fs::is_regular_file(options.profile) ? hw::load_profile(options.profile) : hw::builtin_profile(options.profile);
  const hw::NamedExpert expert = hardware_expert(config.expert, model);
  const hw::CurrentForm current = hw::map_to_current(expert.spec, profile);
  const auto lost = nir::write_expert_nir(current.spec, options.out, {.drop_delays = options.drop_delays});
  std::cout << fmt::format("{}: {} inputs, {} excitatory and {} inhibitory neurons at dt = {} s, written to {}\n",
                           expert.name, current.spec.population("input").size, current.spec.population("exc").size,
                           current.spec.population("inh").size, current.spec.partition.dt_ms / 1000.0, options.out);
  for (const auto& what : lost) std::cout << "not kept: " << what << "\n";
}

}  // namespace

void add_nir_command(CLI::App& app, bool&) {
  auto* nir = app.add_subcommand("nir", "NIR graph files: run one on an input raster, write networks and experts as one");
  nir->require_subcommand(1);

  auto run = std::make_shared<NirRunOptions>();
  auto* run_command = nir->add_subcommand("run", "Run a NIR graph on an input raster (the JSON of NIR's simulate_nir.py)");
  run_command->add_option("graph", run->graph, "The NIR file (.nir)")->required()->check(CLI::ExistingFile);
  run_command->add_option("--input", run->input, "Input JSON: {\"dt\", \"steps\", \"inputs\": {name: raster or events}}")
      ->required()
      ->check(CLI::ExistingFile);
  run_command->add_option("--out", run->out, "Output JSON (counts and spike steps per Output and spiking node)")->required();
  run_command->add_option("--dt", run->dt, "Time step in the graph's time unit (default: the input's \"dt\")")
      ->check(CLI::PositiveNumber);
  run_command->callback([run] { run_graph(*run); });

  auto exported = std::make_shared<NirExportOptions>();
  auto* export_command = nir->add_subcommand("export", "Write a network or a trained expert as a NIR graph file");
  auto* spec = export_command->add_option("--spec", exported->spec, "A NIR graph, read into a network spec and written back")
                   ->check(CLI::ExistingFile);
  auto* expert = export_command->add_option("--expert", exported->expert, "A trained expert (RUN/experts/expert-NNNN.nsx)")
                     ->check(CLI::ExistingFile);
  spec->excludes(expert);
  export_command->add_option("--out", exported->out, "The NIR file to write")->required();
  export_command->add_option("--dt", exported->dt, "With --spec: the time step the graph is read at")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  export_command->add_option("--config", exported->config,
                             "With --expert: the protocol configuration it was trained with; default: the embedded data set");
  export_command->add_option("--profile", exported->profile,
                             "With --expert: the resource profile whose hardware step the current form runs at")
      ->capture_default_str();
  export_command
      ->add_option("--form", exported->form,
                   "With --expert: the form written; 'current', the current-based form the hardware layer maps to")
      ->check([](const std::string& form) {
        return form == "current" ? std::string()
                                 : "'" + form + "': NIR has no conductance synapses, so an expert is written in its "
                                   "current-based form ('current'), the only one";
      })
      ->capture_default_str();
  export_command->add_flag("--drop-delays", exported->drop_delays,
                           "Write per-synapse delays as none (NIR delays act per channel)");
  export_command->callback([exported] {
    if (exported->spec.empty() == exported->expert.empty()) throw CLI::RequiredError("--spec or --expert");
    exported->spec.empty() ? export_expert(*exported) : export_spec(*exported);
  });
}

}  // namespace neuroshard::tools
