#pragma once
// Where the place-recognition ensemble meets the hardware layer, which know nothing of each
// other: trained experts handed to hw/ as their specs, compiled into every form, and the forms
// handed back to the ensemble's comparison (ensemble::compare_forms), which answers the
// protocol's test queries with each; the energy of the priced form's queries; the results printed.
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "neuroshard/ensemble/expert.hpp"
#include "neuroshard/ensemble/pipeline.hpp"
#include "neuroshard/ensemble/report.hpp"
#include "neuroshard/hw/compile.hpp"

namespace neuroshard::tools {

// A trained expert as it answers queries (under the configuration's test-time variant), in the
// form hw/ takes: its spec, named expert-NNNN.
hw::NamedExpert hardware_expert(const ensemble::ExpertConfig& config, const ensemble::ExpertModel& model);

// Every trained expert file (expert-*.nsx) of a folder, in block order, each checked against the
// configuration's training hash. Throws DataError naming the folder when it holds none.
std::vector<ensemble::ExpertModel> load_expert_folder(const std::filesystem::path& folder,
                                                      const ensemble::ExpertConfig& config);

struct ComparisonOptions {
  // The first backend is the one every other is compared with.
  std::vector<hw::Backend> backends{hw::Backend::FloatConductance, hw::Backend::FixedCurrent};
  // Also answer with the first backend on a second, independent draw of the input spikes: its
  // agreement with the first backend is the noise floor every other agreement is read against.
  bool noise_floor = false;
  std::size_t energy_queries = 100;  // the first queries, run once more with operations counted
  hw::Backend priced = hw::Backend::FixedCurrent;  // the fixed-point model those queries run on
  unsigned threads = 0;
  std::filesystem::path counts_folder;  // per expert and backend answers (hw-<backend>-NNNN.nsc), kept for resuming
  std::function<void(std::size_t done, std::size_t total)> progress;
  // Where each backend's similarity matrix and the ground truth go (none when null).
  ensemble::SimilarityFiles* similarity = nullptr;
};

struct BackendAnswers {
  hw::Backend backend;
  int draw = 0;  // of the input spikes: 0 is the one every backend shares, 1 the noise floor's
  ensemble::MethodResult result;
  double spikes_per_query = 0;     // excitatory spikes of the whole ensemble
  double agreement = 1;            // queries whose prediction equals the first backend's
};

struct HardwareComparison {
  std::string protocol;
  std::size_t experts = 0, queries = 0;
  std::uint32_t theta_h = 0;  // the float ensemble's, chosen on the calibration block
  hw::HardwareReport report;  // with the priced energy queries
  std::vector<BackendAnswers> answers;

  nlohmann::ordered_json to_json() const;
  std::string to_table() const;
  std::vector<ensemble::MethodResult> results() const;
};

// Runs every test query of the pipeline's protocol through every test expert in each backend.
// The pipeline's train, record and calibrate stages must be done.
HardwareComparison compare_backends(ensemble::VprPipeline& pipeline, const hw::ResourceProfile& profile,
                                    const hw::CompileOptions& compile_options, const ComparisonOptions& options);

}  // namespace neuroshard::tools
