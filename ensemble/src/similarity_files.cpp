#include "neuroshard/ensemble/similarity_files.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>

#include "neuroshard/core/error.hpp"
#include "neuroshard/ensemble/npy_file.hpp"
#include "neuroshard/ensemble/stable_hash.hpp"

namespace neuroshard::ensemble {

namespace fs = std::filesystem;

SimilarityMatrix similarity_matrix(const Eigen::MatrixXd& scores, const std::vector<bool>& silent) {
  const auto queries = static_cast<std::size_t>(scores.rows()), places = static_cast<std::size_t>(scores.cols());
  if (!silent.empty() && silent.size() != queries)
    fail_parameter("similarity_matrix: {} silent flags for {} queries", silent.size(), queries);
  SimilarityMatrix s{places, queries, std::vector<float>(places * queries, -std::numeric_limits<float>::infinity())};
  // Each query's places from the lowest score up: equal scores get the same float, and a score
  // whose nearest float is not above the one below it takes the next float up, so that every
  // query ranks its places in float32 exactly as in double (a tie never appears or disappears).
  // Within one query the scores are far sparser than the floats, so a move is a step or two;
  // across the whole matrix they are not (SAD's 5 million distinct scores), so the queries are
  // taken one at a time.
  std::vector<std::pair<double, std::size_t>> column(places);  // score, place
  for (std::size_t q = 0; q < queries; ++q) {
    if (!silent.empty() && silent[q]) continue;
    for (std::size_t p = 0; p < places; ++p) {
      const double v = scores(static_cast<Eigen::Index>(q), static_cast<Eigen::Index>(p));
      if (!std::isfinite(v)) fail_parameter("similarity_matrix: score of query {}, place {} is {}", q, p, v);
      column[p] = {v, p};
    }
    std::sort(column.begin(), column.end());
    float below = -std::numeric_limits<float>::infinity();
    for (std::size_t i = 0; i < places; ++i) {
      const auto [v, p] = column[i];
      float f = below;
      if (i == 0 || v != column[i - 1].first) {
        f = static_cast<float>(v);
        if (f <= below) {
          f = std::nextafter(below, std::numeric_limits<float>::infinity());
          ++s.moved;
          s.largest_move = std::max(s.largest_move, static_cast<double>(f) - static_cast<double>(static_cast<float>(v)));
        }
      }
      s.values[p * queries + q] = f;
      below = f;
    }
  }
  return s;
}

Evaluation evaluate_similarity(const SimilarityMatrix& similarity, const GroundTruth& truth) {
  const std::size_t places = similarity.places, queries = similarity.queries;
  Eigen::MatrixXd scores(static_cast<Eigen::Index>(queries), static_cast<Eigen::Index>(places));
  std::vector<bool> silent(queries, true);
  for (std::size_t p = 0; p < places; ++p)
    for (std::size_t q = 0; q < queries; ++q) {
      const float v = similarity.values[p * queries + q];
      silent[q] = silent[q] && std::isinf(v) && v < 0;
      scores(Eigen::Index(q), Eigen::Index(p)) = v;
    }
  // A silent query's scores do not count; evaluate() refuses scores that are not finite.
  for (std::size_t q = 0; q < queries; ++q)
    if (silent[q]) scores.row(Eigen::Index(q)).setZero();
  return evaluate(scores, truth, silent);
}

bool same_answers(const Evaluation& a, const Evaluation& b) {
  return a.predictions == b.predictions && a.ties == b.ties && a.silent == b.silent && a.p_at_100r == b.p_at_100r &&
         a.recall_curve == b.recall_curve;
}

std::string similarity_id(std::string_view method) {
  std::string id;
  for (const char c : method) {
    const auto u = static_cast<unsigned char>(c);
    if (std::isalnum(u) || c == '.')
      id += static_cast<char>(std::tolower(u));
    else if (!id.empty() && id.back() != '-')
      id += '-';
  }
  while (!id.empty() && id.back() == '-') id.pop_back();
  if (id.empty()) id = "method";
  if (id.size() <= 120) return id;
  // Its two ends, where a name says what it is ("ensemble-snn-regularised-..." and
  // "...-sequence-l-10"), cut at dashes, around a hash of the whole name.
  std::string head = id.substr(0, 50), tail = id.substr(id.size() - 50);
  if (const auto dash = head.rfind('-'); dash != std::string::npos && dash > 0) head.resize(dash);
  if (const auto dash = tail.find('-'); dash != std::string::npos && dash + 1 < tail.size()) tail.erase(0, dash + 1);
  return fmt::format("{}-{:016x}-{}", head, stable_hash(method), tail);
}

std::string ground_truth_name(std::size_t tolerance, std::size_t primary) {
  if (tolerance == primary) return "ground_truth";
  return tolerance > primary ? "ground_truth_soft" : "ground_truth_strict";
}

SimilarityFiles::SimilarityFiles(fs::path folder, std::string suffix)
    : folder_(std::move(folder)), suffix_(std::move(suffix)) {}

std::string SimilarityFiles::write(const std::string& method, const SimilarityMatrix& similarity) {
  auto known = files_.find(method);
  if (known == files_.end()) {
    const std::string stem = fmt::format("similarity{}/{}", suffix_, similarity_id(method));
    std::string file = stem + ".npy";
    for (int n = 2;; ++n) {
      bool taken = false;
      for (const auto& [other, path] : files_) taken = taken || path == file;
      if (!taken) break;
      file = fmt::format("{}-{}.npy", stem, n);
    }
    known = files_.emplace(method, file).first;
  }
  fs::create_directories(folder_ / fs::path(known->second).parent_path());
  write_npy(folder_ / known->second, similarity.values, similarity.places, similarity.queries);
  return known->second;
}

std::string SimilarityFiles::write_ground_truth(const std::string& name, const GroundTruth& truth) const {
  const std::string file = name + suffix_ + ".npy";
  fs::create_directories(folder_);
  write_npy(folder_ / file, truth.places_by_queries(), truth.places(), truth.queries());
  return file;
}

void remove_similarity_files(const fs::path& folder, std::string_view suffix) {
  std::error_code error;
  const fs::path similarity = folder / fmt::format("similarity{}", suffix);
  fs::remove_all(similarity, error);
  if (error) throw Error(fmt::format("cannot remove '{}': {}", similarity.string(), error.message()));
  for (const char* name : {"ground_truth", "ground_truth_soft", "ground_truth_strict"}) {
    const fs::path file = folder / fmt::format("{}{}.npy", name, suffix);
    fs::remove(file, error);
    if (error) throw Error(fmt::format("cannot remove '{}': {}", file.string(), error.message()));
  }
}

}  // namespace neuroshard::ensemble
