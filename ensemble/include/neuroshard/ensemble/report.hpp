#pragma once
// Result files of an evaluation: one entry per method, as JSON (results.json), as CSV rows
// (results.csv), as pictures of the precision-recall and recall@N curves (PNG and SVG), and as
// a text table for the terminal. Accuracy numbers are fractions in [0, 1] in the files and
// percentages in the table. Every file is written atomically.
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "neuroshard/ensemble/metrics.hpp"

namespace neuroshard::ensemble {

// A hyper-parameter chosen by tuning, with where it came from, e.g.
// {"theta_h", 20, "calibration block places 0..499, best P@100R over {0, 5, ..., 200}"}.
struct TunedParameter {
  std::string name;
  nlohmann::ordered_json value;
  std::string source;
};

struct StageTime {
  std::string stage;  // e.g. "train", "record", "calibrate", "query"
  double seconds = 0.0;
};

// Everything the result files hold about one method under one protocol; filled by the caller.
struct MethodResult {
  std::string protocol;      // e.g. "nordland-sw"
  std::string method;        // e.g. "ensemble-snn", "sad", "ensemble-snn+seq4"
  std::string ground_truth;  // e.g. "same place index, tolerance 0"
  Evaluation evaluation;
  std::vector<TunedParameter> tuned;
  std::uint64_t seed = 0;
  std::vector<StageTime> stage_seconds;  // in the order the stages ran
  std::string software_version;
  // What the entry is, for programs that read results.json:
  std::string kind = "ensemble";  // "sad", "ensemble", "templates" or "single-snn"
  std::string input = "plain";    // "plain" or the name of the transformation the images went through
  bool regularised = false;       // hyperactive neurons removed (theta_h > 0)
  int sequence_length = 1;        // 1 for single queries
  bool recommended = false;       // an entry of the recommended method (configs/recommended/)
  // Its .npy files beside the results file (similarity_files.hpp), paths relative to its folder;
  // empty when none were written.
  std::string similarity_file{};
  std::string ground_truth_file{};
  // The predictions, ties, P@100R and R@N computed from the float32 similarity file equal these.
  bool similarity_reproduces = false;
};

// The results.json document:
// {"format": "neuroshard-results", "format_version": 1, "results": [entry, ...]} where an entry
// holds protocol, method, kind, input, regularised, sequence_length, recommended, ground_truth,
// (where written) similarity_file, ground_truth_file and similarity_reproduces, queries, places, silent_queries, p_at_100r,
// recall_at {"1", "5", "10", "15", "20", "25"}, pr_auc, pr_auc_rule, recall_at_100p, ties,
// tuned [{name, value, source}], seed, stage_seconds {stage: seconds}, software_version and
// curves {precision_recall: {threshold: [...], precision: [...], recall: [...]} (index i is the
// i-th point of the sweep; the threshold of the silent queries, -infinity, is written as null),
// recall_at_n: [R@1 .. R@25]}.
nlohmann::ordered_json results_to_json(std::span<const MethodResult> results);

// A header line and one row per method (RFC 4180 quoting). Stage times are one column per stage
// name ("seconds_<stage>", in order of first appearance, empty where a method lacks the stage);
// tuned parameters are one column "name=value (source); ...".
std::string results_csv(std::span<const MethodResult> results);

// The prediction of every query by every method: a header line "query,<method>,..." and one row
// per query, its index then each method's predicted place (indices of the evaluated queries and
// places, counted from 0; empty for a silent query). The methods must have the same queries.
std::string predictions_csv(std::span<const MethodResult> results);

// Aligned text table: protocol, method, queries, P@100R, R@5, R@10, R@25, AUC, R@100P, ties, silent;
// the methods by their short names (method_names.hpp), followed by the legend that spells them out.
std::string comparison_table(std::span<const MethodResult> results);

// Precision (y) against recall (x), one polyline per method, in percent.
std::string pr_curve_svg(std::span<const MethodResult> results);
std::vector<std::uint8_t> pr_curve_png(std::span<const MethodResult> results);
// R@N (y) against N = 1..25 (x), one polyline per method.
std::string recall_at_n_svg(std::span<const MethodResult> results);
std::vector<std::uint8_t> recall_at_n_png(std::span<const MethodResult> results);

// Writes results.csv, pr_curve.png, pr_curve.svg, recall_at_n.png, recall_at_n.svg and, last,
// results.json (with its checksum, see result_file.hpp) into `folder` (created when missing): a
// results.json is only ever beside the complete set. Each name takes `suffix` before its
// extension (results_fixed.json, pr_curve_fixed.png, ... for "_fixed"), so that the reports of
// other answers to the same queries sit beside the float ensemble's.
void write_report(const std::filesystem::path& folder, std::span<const MethodResult> results,
                  std::string_view suffix = "");

// Removes the files write_report writes with that suffix, the results file first, and the
// similarity and ground-truth files of that report (similarity_files.hpp).
void remove_report(const std::filesystem::path& folder, std::string_view suffix = "");

}  // namespace neuroshard::ensemble
