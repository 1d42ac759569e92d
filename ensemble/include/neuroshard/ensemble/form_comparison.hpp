#pragma once
// The ensemble answering the protocol's test queries with several forms of its experts (the float
// model, a chip's float-current or fixed-point emulation, ...) on the same input spikes, each
// scored by the same fusion, hyperactive mask and theta_h as the float ensemble. The caller gives
// the forms as specs (each a rewrite of a test expert's answering_spec); the ensemble runs
// whichever it is given and knows nothing of what they are.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "neuroshard/core/network_spec.hpp"
#include "neuroshard/ensemble/pipeline.hpp"
#include "neuroshard/ensemble/report.hpp"

namespace neuroshard::ensemble {

struct ExpertForm {
  // Names the method (ensemble-snn-<name>, '_' as '-') and the kept answers (<prefix>-<name>-NNNN.nsc).
  std::string name;
  // The form of test expert i (of VprPipeline::test_set()): a spec with an "input" population,
  // whose "exc" spikes answer.
  std::function<const NetworkSpec&(std::size_t expert)> spec;
  // What the form's answers depend on beyond the expert, the protocol and the queries (a chip,
  // options); a kept answer file must have been made with the same. Empty: nothing else.
  std::string depends_on{};
};

struct FormComparisonOptions {
  // Also answer with the first form on a second, independent draw of the input spikes: its
  // agreement with the first form is the noise floor every other agreement is read against.
  bool noise_floor = false;
  unsigned threads = 0;
  std::filesystem::path counts_folder;  // per expert and form answers, kept for resuming
  std::string counts_prefix = "forms";  // of the kept answer files
  std::function<void(std::size_t done, std::size_t total)> progress;
  // Where each form's similarity matrix and the ground truth go (none when null).
  SimilarityFiles* similarity = nullptr;
};

struct FormAnswers {
  std::string form;
  int draw = 0;  // of the input spikes: 0 is the one every form shares, 1 the noise floor's
  MethodResult result;
  double spikes_per_query = 0;  // excitatory spikes of the whole ensemble
  double agreement = 1;         // queries whose prediction equals the first form's
};

// The method name of a form's answers ("ensemble-snn-fixed-current", with " (another input
// draw)" for the noise floor's).
std::string form_method_name(const std::string& form, int draw);

// Runs every test query of the pipeline's protocol through every test expert in each form. The
// pipeline's train, record and calibrate stages must be done.
std::vector<FormAnswers> compare_forms(VprPipeline& pipeline, std::span<const ExpertForm> forms,
                                       const FormComparisonOptions& options);

}  // namespace neuroshard::ensemble
