#pragma once
// Ways to connect two populations. Each description builds its projection when handed to
// Partition::connect; Dense and Sparse accept a plasticity rule, the uniform ones are static.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "neuroshard/core/matrix_projection.hpp"
#include "neuroshard/core/partition.hpp"

namespace neuroshard::models {

namespace detail {
std::uint16_t delay_steps(double delay_ms, const TimeGrid& time, const char* what);  // named `what` in errors

template <class... Rule>
auto make_matrix_projection(const ProjectionSite& site, SynapseMatrix matrix, Rule&&... rule) {
  static_assert(sizeof...(Rule) <= 1, "a projection takes at most one plasticity rule");
  if constexpr (sizeof...(Rule) == 0) {
    return std::make_unique<MatrixProjection<>>(site.source, site.target, site.port, std::move(matrix));
  } else {
    auto projection = std::make_unique<MatrixProjection<std::decay_t<Rule>...>>(
        site.source, site.target, site.port, std::move(matrix), std::forward<Rule>(rule)...);
    projection->rule().attach(projection->matrix(), site.time);
    return projection;
  }
}
}  // namespace detail

// Every source to every target. weights and delays_ms are (sources x targets); an empty
// delays_ms means every synapse has delay_ms.
struct Dense {
  static constexpr std::string_view name = "dense";
  Eigen::MatrixXf weights;
  Eigen::MatrixXf delays_ms{};
  double delay_ms = 0;

  SynapseMatrix matrix(const ProjectionSite& site) const;
  template <class... Rule>
  auto build(const ProjectionSite& site, Rule&&... rule) const {
    return detail::make_matrix_projection(site, matrix(site), std::forward<Rule>(rule)...);
  }
  // The weights and delays a matrix holds now (each pair of neurons has at most one synapse).
  static Dense read_back(const SynapseMatrix& matrix, const TimeGrid& time);
};

// Compressed sparse rows: the targets of source s are targets[row_offsets[s] .. row_offsets[s+1]).
struct Sparse {
  static constexpr std::string_view name = "sparse";
  std::vector<std::uint32_t> row_offsets;
  std::vector<Index> targets;
  std::vector<float> weights;
  std::vector<float> delays_ms{};  // empty: every synapse has delay_ms
  double delay_ms = 0;

  SynapseMatrix matrix(const ProjectionSite& site) const;
  template <class... Rule>
  auto build(const ProjectionSite& site, Rule&&... rule) const {
    return detail::make_matrix_projection(site, matrix(site), std::forward<Rule>(rule)...);
  }
};

// Source i to target i, one weight for all.
struct OneToOne {
  static constexpr std::string_view name = "one_to_one";
  float weight;
  double delay_ms = 0;
  std::unique_ptr<ProjectionBase> build(const ProjectionSite& site) const;
};

// Source i to every target j != i, one weight for all (lateral inhibition).
struct AllToAllButSelf {
  static constexpr std::string_view name = "all_to_all_but_self";
  float weight;
  double delay_ms = 0;
  std::unique_ptr<ProjectionBase> build(const ProjectionSite& site) const;
};

}  // namespace neuroshard::models
