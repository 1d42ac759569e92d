#include "neuroshard/models/connectivity.hpp"

#include <limits>

#include "neuroshard/models/weight_matrix.hpp"

namespace neuroshard::models {

namespace detail {
std::uint16_t delay_steps(double delay_ms, const TimeGrid& time, const char* what) {
  const Step steps = time.steps(delay_ms, what);
  if (steps > std::numeric_limits<std::uint16_t>::max())
    fail_parameter("{} = {} is {} steps, more than the {} a synapse can hold", what, delay_ms, steps,
                   std::numeric_limits<std::uint16_t>::max());
  return static_cast<std::uint16_t>(steps);
}
}  // namespace detail

namespace {

// The delay of one synapse in steps; the name of its entry (`name()`) is formatted only when the
// delay is refused, since formatting one per synapse would cost more than the conversion.
template <class Name>
std::uint16_t entry_delay_steps(double delay_ms, const TimeGrid& time, Name&& name) {
  try {
    return detail::delay_steps(delay_ms, time, "delay_ms");
  } catch (const ParameterError&) {
    return detail::delay_steps(delay_ms, time, name().c_str());
  }
}

// Runs `build` with the projection named in any parameter error it raises, so that a message
// about one synapse or delay says which projection it belongs to.
template <class Build>
SynapseMatrix naming_projection(const ProjectionSite& site, Build&& build) {
  try {
    return build();
  } catch (const ParameterError& e) {
    throw ParameterError(fmt::format("projection {} -> {}: {}", site.source.name(), site.target.name(), e.what()));
  }
}

void require_shape(const char* what, Eigen::Index rows, Eigen::Index cols, const ProjectionSite& site) {
  if (rows != Eigen::Index(site.source.size()) || cols != Eigen::Index(site.target.size()))
    fail_parameter("projection {} -> {}: {} is {}x{}, expected {}x{} (source size x target size)", site.source.name(),
                   site.target.name(), what, rows, cols, site.source.size(), site.target.size());
}

// A projection whose synapses all share one weight and one delay; the pattern decides the targets.
template <class Pattern>
class UniformProjection final : public ProjectionBase {
 public:
  UniformProjection(const ProjectionSite& site, float weight, Step delay)
      : ProjectionBase(site.source, site.target, site.port), weight_(weight), delay_(delay) {}

  Step max_delay_steps() const override { return delay_; }
  std::size_t synapse_count() const override { return Pattern::synapses(source_.size(), target_.size()); }
  void deliver_pre(const StepContext& ctx) override {
    if (ctx.step < delay_) return;
    for (Index s : source_.history().at(ctx.step - delay_))
      events_ += Pattern::deliver(port_, target_.size(), s, weight_);
  }

 private:
  float weight_;
  Step delay_;
};

struct OneToOnePattern {
  static std::size_t synapses(std::size_t n, std::size_t) { return n; }
  static std::uint64_t deliver(float* port, std::size_t, Index s, float w) {
    port[s] += w;
    return 1;
  }
};

struct AllButSelfPattern {
  static std::size_t synapses(std::size_t n, std::size_t) { return n * (n - 1); }
  static std::uint64_t deliver(float* __restrict port, std::size_t n, Index s, float w) {
    for (std::size_t j = 0; j < s; ++j) port[j] += w;
    for (std::size_t j = s + 1; j < n; ++j) port[j] += w;
    return n - 1;
  }
};

}  // namespace

SynapseMatrix Dense::matrix(const ProjectionSite& site) const {
  require_shape("weights", weights.rows(), weights.cols(), site);
  const bool per_synapse_delay = delays_ms.size() > 0;
  if (per_synapse_delay) require_shape("delays_ms", delays_ms.rows(), delays_ms.cols(), site);
  return naming_projection(site, [&] {
    const std::uint16_t uniform = detail::delay_steps(delay_ms, site.time, "delay_ms");
    std::vector<Synapse> synapses;
    synapses.reserve(static_cast<std::size_t>(weights.size()));
    for (Index i = 0; i < site.source.size(); ++i)
      for (Index j = 0; j < site.target.size(); ++j) {
        const std::uint16_t delay =
            per_synapse_delay
                ? entry_delay_steps(delays_ms(i, j), site.time, [&] { return fmt::format("delays_ms({}, {})", i, j); })
                : uniform;
        synapses.push_back({i, j, weights(i, j), delay});
      }
    return SynapseMatrix(site.source.size(), site.target.size(), synapses);
  });
}

Dense Dense::read_back(const SynapseMatrix& matrix, const TimeGrid& time) {
  Dense dense{dense_weights(matrix)};
  dense.delays_ms = Eigen::MatrixXf::Zero(dense.weights.rows(), dense.weights.cols());
  for (std::uint32_t k = 0; k < matrix.size(); ++k)
    dense.delays_ms(matrix.source(k), matrix.target(k)) = static_cast<float>(time.ms(matrix.delay(k)));
  return dense;
}

SynapseMatrix Sparse::matrix(const ProjectionSite& site) const {
  const std::size_t sources = site.source.size();
  if (row_offsets.size() != sources + 1)
    fail_parameter("projection {} -> {}: row_offsets has {} entries, expected {} (sources + 1)", site.source.name(),
                   site.target.name(), row_offsets.size(), sources + 1);
  if (row_offsets.front() != 0)
    fail_parameter("projection {} -> {}: row_offsets starts at {}, expected 0", site.source.name(), site.target.name(),
                   row_offsets.front());
  if (row_offsets.back() != targets.size() || weights.size() != targets.size())
    fail_parameter("projection {} -> {}: row_offsets ends at {}, targets has {} and weights {} entries; all must agree",
                   site.source.name(), site.target.name(), row_offsets.back(), targets.size(), weights.size());
  if (!delays_ms.empty() && delays_ms.size() != targets.size())
    fail_parameter("projection {} -> {}: delays_ms has {} entries, expected {}", site.source.name(),
                   site.target.name(), delays_ms.size(), targets.size());
  return naming_projection(site, [&] {
    const std::uint16_t uniform = detail::delay_steps(delay_ms, site.time, "delay_ms");
    std::vector<Synapse> synapses;
    synapses.reserve(targets.size());
    for (Index i = 0; i < sources; ++i) {
      if (row_offsets[i] > row_offsets[i + 1])
        fail_parameter("row_offsets must not decrease, got {} then {} at source {}", row_offsets[i], row_offsets[i + 1],
                       i);
      for (std::uint32_t k = row_offsets[i]; k < row_offsets[i + 1]; ++k) {
        if (targets[k] >= site.target.size())
          fail_parameter("targets[{}] = {} (source {}) is out of range, expected < {} (target size)", k, targets[k], i,
                         site.target.size());
        const std::uint16_t delay =
            delays_ms.empty()
                ? uniform
                : entry_delay_steps(delays_ms[k], site.time, [&] { return fmt::format("delays_ms[{}]", k); });
        synapses.push_back({i, targets[k], weights[k], delay});
      }
    }
    return SynapseMatrix(sources, site.target.size(), synapses);
  });
}

std::unique_ptr<ProjectionBase> OneToOne::build(const ProjectionSite& site) const {
  require_equal_sizes("one-to-one", site);
  return std::make_unique<UniformProjection<OneToOnePattern>>(site, weight,
                                                              detail::delay_steps(delay_ms, site.time, "delay_ms"));
}

std::unique_ptr<ProjectionBase> AllToAllButSelf::build(const ProjectionSite& site) const {
  require_equal_sizes("all-to-all-but-self", site);
  return std::make_unique<UniformProjection<AllButSelfPattern>>(site, weight,
                                                                detail::delay_steps(delay_ms, site.time, "delay_ms"));
}

}  // namespace neuroshard::models
