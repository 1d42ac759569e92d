#pragma once
// The place-recognition protocol as stages that each read and write files in one output folder,
// so that every stage can run alone and an interrupted run resumes where it stopped:
//   train      one expert per block of places (calibration and test blocks), in parallel;
//              each expert is saved the moment it is trained (OUT/experts/)
//   record     every expert shown every reference place of its block set (OUT/counts/record-*)
//   calibrate  calibration queries, theta_h chosen on the calibration block only (OUT/calibration.json)
//   evaluate   test queries, fusion with and without hyperactive neurons, sequence matching,
//              baselines, results files and plots (OUT/results.*, OUT/diagnostics.json,
//              OUT/predictions.csv), each method's similarity matrix and the ground truth as
//              .npy (OUT/similarity/, OUT/ground_truth*.npy: similarity_files.hpp)
// Run by several processes (a Communicator of several ranks), the experts are spread over the
// ranks (expert_placement.hpp): each rank trains, records and answers the queries with its own
// experts and scores their places; rank 0 gathers what the metrics need (distributed_scores.hpp)
// and alone writes the stage, calibration, diagnostics and results files. The files of an
// expert or a pass do not depend on the rank that made them: a run resumes with any number of ranks.
#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <memory>
#include <string>
#include <vector>

#include "neuroshard/ensemble/communicator.hpp"
#include "neuroshard/ensemble/expert.hpp"
#include "neuroshard/ensemble/protocol_config.hpp"
#include "neuroshard/ensemble/report.hpp"
#include "neuroshard/ensemble/responses.hpp"
#include "neuroshard/ensemble/similarity_files.hpp"

namespace neuroshard::ensemble {

// Told about the progress of long stages: (stage, units done, units in all).
using StageProgress = std::function<void(const std::string& stage, std::size_t done, std::size_t total)>;

class VprPipeline {
 public:
  // Trained experts live in `experts` (default OUT/experts): experts trained once serve every
  // test-time variant. Every rank of `comm` constructs the pipeline and calls the same stages.
  VprPipeline(ProtocolConfig config, std::filesystem::path out, StageProgress progress = {},
              std::filesystem::path experts = {}, const Communicator& comm = serial_communicator());
  ~VprPipeline();

  void train();
  void record();
  void calibrate();
  void evaluate();
  void run();  // all stages in order

  // What another backend (for example the fixed-point hardware emulation) needs to answer the
  // test queries and be scored exactly like the float ensemble: the trained test experts, their
  // record-pass activity, the calibrated theta_h and the query images of the test block. Every
  // test expert, whatever the rank: a single-process operation.
  struct TestSet {
    std::vector<ExpertModel> experts;
    std::vector<std::vector<std::uint32_t>> activity;
    std::uint32_t theta_h = 0;
    std::vector<PlaceImage> queries;
  };
  TestSet test_set();
  // Scores per-expert query counts (one matrix per test expert, queries x neurons) by the
  // protocol's fusion rule with theta_h, at the protocol's tolerance; given `files`, writes the
  // similarity and ground-truth matrices there and names them in the result.
  MethodResult score(const std::string& method, const std::vector<SpikeCounts>& query_counts, const TestSet& set,
                     SimilarityFiles* files = nullptr) const;

  const ProtocolConfig& config() const { return config_; }
  // Filled by evaluate() on rank 0 (empty on the other ranks).
  const std::vector<MethodResult>& results() const { return results_; }
  std::uint32_t theta_h() const { return theta_h_; }

 private:
  struct Block {
    std::size_t index;
    PlaceRange places;
    bool calibration;
    int rank;  // the rank that holds the expert
  };
  struct Data;
  struct OwnPlaces;

  void load_data();
  // The blocks of the calibration or test set: every one, or those of this rank only.
  std::vector<const Block*> blocks_of(bool calibration, bool own_only) const;
  OwnPlaces own_places(bool calibration) const;
  const PlaceRange& block_set(const Block& b) const { return b.calibration ? config_.calibration : config_.test; }
  std::filesystem::path expert_file(const Block& b) const;
  std::filesystem::path counts_file(const Block& b, const char* pass) const;
  std::uint64_t counts_hash(const Block& b, const char* pass) const;
  std::string truth_description(std::size_t tolerance) const;  // as results name their ground truth
  std::vector<ExpertModel> load_experts(bool calibration, bool own_only = true) const;
  // Runs (or loads, when already on disk) one pass for the chosen blocks.
  std::vector<Responses> responses(bool calibration, Pass pass, const std::string& stage, bool own_only = true);
  // With a theta grid: the uniform theta calibration.json holds (read on rank 0, sent to all).
  void adopt_calibrated_theta_test(const nlohmann::json& calibration, const std::filesystem::path& file);
  // Collective: the longest time of any rank, written by rank 0.
  void record_stage_time(const std::string& stage, double seconds);

  ProtocolConfig config_;
  std::filesystem::path out_;
  std::filesystem::path experts_;
  StageProgress progress_;
  const Communicator& comm_;
  std::unique_ptr<Data> data_;
  std::vector<Block> blocks_;
  std::uint32_t theta_h_ = 0;
  std::vector<MethodResult> results_;
};

}  // namespace neuroshard::ensemble
