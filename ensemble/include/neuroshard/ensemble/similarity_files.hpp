#pragma once
// An evaluation in the form place-recognition tools read (VPR_Tutorial's metrics, VPRTempo, LENS,
// VPR-Bench): .npy matrices beside results.json, which names each entry's files.
//   similarity<suffix>/<id>.npy  float32, shape (reference places, queries): S[p, q] is the score
//                                the method ranked place p by for query q, higher = more similar
//                                (the fused spike scores, SAD's negated distance, the sequence
//                                score -D_L: metrics.hpp). A silent query (no expert spiked) has
//                                -inf for every place.
//   ground_truth<suffix>.npy     bool, the same shape: true where place p is a correct answer for
//                                query q, at the protocol's tolerance or from its ground-truth file
//   ground_truth_soft / _strict  the second tolerance a protocol reports, when it is wider /
//   <suffix>.npy                 narrower than the protocol's
// Each score is rounded from double to the nearest float32, except that where two different
// scores of one query would round to one float32 the higher takes the next float32 up (as many
// steps as it needs, a step or two): every query ranks its places in the file exactly as in
// double, so a tool that ranks by it (ties to the lower place index, metrics.hpp) gets the
// entry's predictions, ties, P@100R and R@N; each entry also says whether that was checked true.
// Across queries the scores are only rounded, so a precision-recall curve from the file (which
// compares the queries' best scores) may differ from the entry's where two queries' best scores
// are within a float32 step.
#include <Eigen/Core>

#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "neuroshard/ensemble/ground_truth.hpp"
#include "neuroshard/ensemble/metrics.hpp"

namespace neuroshard::ensemble {

struct SimilarityMatrix {
  std::size_t places = 0, queries = 0;
  std::vector<float> values;  // row-major: values[p * queries + q]
  // The distinct scores of a query that took a float above their nearest one, and the largest move.
  std::size_t moved = 0;
  double largest_move = 0.0;
};

// From a score matrix (queries x places, as evaluate() takes it) and its silent queries (may be
// empty: none silent), by the rounding above. Throws ParameterError for a score that is not finite.
SimilarityMatrix similarity_matrix(const Eigen::MatrixXd& scores, const std::vector<bool>& silent = {});

// evaluate() of the float32 scores, a query whose scores are all -inf being silent: the figures a
// tool computes from the file.
Evaluation evaluate_similarity(const SimilarityMatrix& similarity, const GroundTruth& truth);

// Whether two evaluations give the same answers: predictions, ties, P@100R and every R@N.
bool same_answers(const Evaluation& a, const Evaluation& b);

// The file-name stem of a method: its name in lower case, every run of characters other than
// letters, digits and '.' made one '-'. A stem longer than 120 characters keeps its first and
// its last words up to 50 characters each (what the method is, and its sequence length), with a
// hash of the whole name between them.
std::string similarity_id(std::string_view method);

// The name of the ground-truth file of `tolerance` in a protocol whose own tolerance is `primary`.
std::string ground_truth_name(std::size_t tolerance, std::size_t primary);

// The .npy files of one report in `folder`; names carry `suffix` as write_report's do.
class SimilarityFiles {
 public:
  explicit SimilarityFiles(std::filesystem::path folder, std::string suffix = "");

  // Writes the matrix of `method`; returns the file's path relative to the folder, with '/'.
  // Two methods whose stems coincide get distinct files (the second a "-2" more).
  std::string write(const std::string& method, const SimilarityMatrix& similarity);
  // Writes `truth` (queries x places) as <name><suffix>.npy; returns its relative path.
  std::string write_ground_truth(const std::string& name, const GroundTruth& truth) const;

 private:
  std::filesystem::path folder_;
  std::string suffix_;
  std::map<std::string, std::string> files_;  // method -> its relative path
};

// Removes the similarity folder and the ground-truth files of a report with that suffix.
void remove_similarity_files(const std::filesystem::path& folder, std::string_view suffix = "");

}  // namespace neuroshard::ensemble
