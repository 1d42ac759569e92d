#include "neuroshard/hw/fixed_synapses.hpp"

#include <vector>

#include "neuroshard/core/aligned_vector.hpp"
#include "neuroshard/core/error.hpp"
#include "neuroshard/core/population.hpp"
#include "neuroshard/core/synapse_matrix.hpp"
#include "neuroshard/hw/fixed_arithmetic.hpp"
#include "neuroshard/hw/fixed_compartment.hpp"
#include "neuroshard/hw/fixed_conductance_compartment.hpp"

namespace neuroshard::hw {

namespace {

// The integer dendritic accumulator the site's port names: a current compartment has one, a
// conductance compartment one per channel.
std::int32_t* accumulator_of(const ProjectionSite& site) {
  if (auto* current = dynamic_cast<Population<FixedCompartment>*>(&site.target))
    return FixedCompartment::integer_port(current->state());
  if (auto* conductance = dynamic_cast<Population<FixedConductanceCompartment>*>(&site.target)) {
    const auto& ports = FixedConductanceCompartment::ports;
    for (std::size_t k = 0; k < ports.size(); ++k)
      if (ports[k] == site.port) return FixedConductanceCompartment::integer_port(conductance->state(), k);
    fail_parameter("projection {} -> {}: '{}' has no port '{}' (ports: ge, gi)", site.source.name(), site.target.name(),
                   site.target.name(), site.port);
  }
  fail_parameter("projection {} -> {}: integer synapses need a '{}' or '{}' target, but '{}' is '{}'",
                 site.source.name(), site.target.name(), FixedCompartment::name, FixedConductanceCompartment::name,
                 site.target.name(), site.target.model_name());
}

void require_exponent(const ProjectionSite& site, int exponent) {
  if (exponent < fixed::kWeightExponentMin || exponent > fixed::kWeightExponentMax)
    fail_parameter("projection {} -> {}: weight exponent must be in {} .. {}, got {}", site.source.name(),
                   site.target.name(), fixed::kWeightExponentMin, fixed::kWeightExponentMax, exponent);
}

void require_mantissa(const ProjectionSite& site, std::int64_t mantissa) {
  if (mantissa < -256 || mantissa > 255)
    fail_parameter("projection {} -> {}: weight mantissa must be in -256 .. 255 (8 bits and sign), got {}",
                   site.source.name(), site.target.name(), mantissa);
}

std::uint16_t checked_delay(const ProjectionSite& site, std::int64_t steps) {
  if (steps < 0 || steps > 0xFFFF)
    fail_parameter("projection {} -> {}: delay must be in 0 .. 65535 steps, got {}", site.source.name(),
                   site.target.name(), steps);
  return static_cast<std::uint16_t>(steps);
}

// Wrapping add: the accumulator is a register, its overflow is defined (and wrapped again to the
// compartment's accumulator width).
inline void accumulate(std::int32_t& slot, std::int32_t w) {
  slot = static_cast<std::int32_t>(static_cast<std::uint32_t>(slot) + static_cast<std::uint32_t>(w));
}

// Per-synapse integer weights and delays. Weights cannot change, so a spike's whole row is
// scattered when it is emitted into a ring of future per-step input sums (slot = arrival step);
// each step, the slot that arrives now is added to the compartments' accumulators.
class IntegerMatrixProjection final : public ProjectionBase {
 public:
  IntegerMatrixProjection(const ProjectionSite& site, std::int32_t* accumulator, SynapseMatrix matrix)
      : ProjectionBase(site.source, site.target, site.port), matrix_(std::move(matrix)), accumulator_(accumulator) {
    // The matrix carries each synapse's scaled weight as a float, exactly (|w| < 2^24); keep it as an integer.
    weights_.reserve(matrix_.size());
    for (float w : matrix_.weights()) weights_.push_back(static_cast<std::int32_t>(w));
    std::size_t slots = 1;
    while (slots < static_cast<std::size_t>(matrix_.max_delay_steps()) + 1) slots *= 2;
    ring_.assign(slots * matrix_.targets(), 0);
    arrivals_.assign(slots, 0);
    ring_mask_ = slots - 1;
  }

  Step max_delay_steps() const override { return matrix_.max_delay_steps(); }
  std::size_t synapse_count() const override { return matrix_.size(); }

  void deliver_pre(const StepContext& ctx) override {
    const std::size_t n = matrix_.targets();
    std::int32_t* __restrict ring = ring_.data();
    const std::int32_t* __restrict weight = weights_.data();
    const Index* __restrict target = matrix_.target_ids().data();
    const std::uint16_t* __restrict delay = matrix_.delays().data();
    const Step max_delay = matrix_.max_delay_steps();
    for (Index s : source_.spikes()) {
      const std::uint32_t first = matrix_.row_begin(s), last = matrix_.row_end(s);
      for (std::uint32_t k = first; k < last; ++k)
        accumulate(ring[(static_cast<std::size_t>(ctx.step + delay[k]) & ring_mask_) * n + target[k]], weight[k]);
      for (Step d = 0; d <= max_delay; ++d)  // events are counted when they arrive, as the engine does
        arrivals_[static_cast<std::size_t>(ctx.step + d) & ring_mask_] += matrix_.group_end(s, d) - matrix_.group_begin(s, d);
    }
    const std::size_t slot = static_cast<std::size_t>(ctx.step) & ring_mask_;
    events_ += arrivals_[slot];
    arrivals_[slot] = 0;
    std::int32_t* __restrict now = ring + slot * n;
    std::int32_t* __restrict acc = accumulator_;
    for (std::size_t j = 0; j < n; ++j) {
      accumulate(acc[j], now[j]);
      now[j] = 0;
    }
  }

 private:
  SynapseMatrix matrix_;
  std::vector<std::int32_t> weights_;
  std::int32_t* accumulator_;
  AlignedVector<std::int32_t> ring_;     // (power-of-two slots) x targets
  std::vector<std::uint64_t> arrivals_;  // synapses arriving per slot
  std::size_t ring_mask_ = 0;
};

// One weight and one delay for every synapse; the pattern decides the targets.
template <class Pattern>
class IntegerUniformProjection final : public ProjectionBase {
 public:
  IntegerUniformProjection(const ProjectionSite& site, std::int32_t* accumulator, std::int32_t weight, Step delay)
      : ProjectionBase(site.source, site.target, site.port), weight_(weight), delay_(delay), accumulator_(accumulator) {}

  Step max_delay_steps() const override { return delay_; }
  std::size_t synapse_count() const override { return Pattern::synapses(source_.size()); }
  void deliver_pre(const StepContext& ctx) override {
    if (ctx.step < delay_) return;
    for (Index s : source_.history().at(ctx.step - delay_)) events_ += Pattern::deliver(accumulator_, target_.size(), s, weight_);
  }

 private:
  std::int32_t weight_;
  Step delay_;
  std::int32_t* accumulator_;
};

struct OneToOnePattern {
  static std::size_t synapses(std::size_t n) { return n; }
  static std::uint64_t deliver(std::int32_t* acc, std::size_t, Index s, std::int32_t w) {
    accumulate(acc[s], w);
    return 1;
  }
};

struct AllButSelfPattern {
  static std::size_t synapses(std::size_t n) { return n * (n - 1); }
  static std::uint64_t deliver(std::int32_t* __restrict acc, std::size_t n, Index s, std::int32_t w) {
    for (std::size_t j = 0; j < s; ++j) accumulate(acc[j], w);
    for (std::size_t j = s + 1; j < n; ++j) accumulate(acc[j], w);
    return n - 1;
  }
};

}  // namespace

std::unique_ptr<ProjectionBase> FixedDense::build(const ProjectionSite& site) const {
  std::int32_t* accumulator = accumulator_of(site);
  require_exponent(site, exponent);
  const auto sources = static_cast<Eigen::Index>(site.source.size()), targets = static_cast<Eigen::Index>(site.target.size());
  if (mantissas.rows() != sources || mantissas.cols() != targets)
    fail_parameter("projection {} -> {}: mantissas is {}x{}, expected {}x{} (source size x target size)",
                   site.source.name(), site.target.name(), mantissas.rows(), mantissas.cols(), sources, targets);
  const bool per_synapse = delay_steps.size() > 0;
  if (per_synapse && (delay_steps.rows() != sources || delay_steps.cols() != targets))
    fail_parameter("projection {} -> {}: delay_steps is {}x{}, expected {}x{}", site.source.name(), site.target.name(),
                   delay_steps.rows(), delay_steps.cols(), sources, targets);
  const std::uint16_t uniform = checked_delay(site, uniform_delay_steps);
  std::vector<Synapse> synapses;
  synapses.reserve(static_cast<std::size_t>(mantissas.size()));
  for (Eigen::Index i = 0; i < sources; ++i)
    for (Eigen::Index j = 0; j < targets; ++j) {
      require_mantissa(site, mantissas(i, j));
      synapses.push_back({static_cast<Index>(i), static_cast<Index>(j),
                          static_cast<float>(fixed::scaled_weight(mantissas(i, j), exponent)),
                          per_synapse ? checked_delay(site, delay_steps(i, j)) : uniform});
    }
  return std::make_unique<IntegerMatrixProjection>(site, accumulator,
                                                   SynapseMatrix(site.source.size(), site.target.size(), synapses));
}

std::unique_ptr<ProjectionBase> FixedOneToOne::build(const ProjectionSite& site) const {
  std::int32_t* accumulator = accumulator_of(site);
  require_equal_sizes("one-to-one", site);
  require_exponent(site, exponent);
  require_mantissa(site, mantissa);
  return std::make_unique<IntegerUniformProjection<OneToOnePattern>>(site, accumulator, fixed::scaled_weight(mantissa, exponent),
                                                                      checked_delay(site, delay_steps));
}

std::unique_ptr<ProjectionBase> FixedAllToAllButSelf::build(const ProjectionSite& site) const {
  std::int32_t* accumulator = accumulator_of(site);
  require_equal_sizes("all-to-all-but-self", site);
  require_exponent(site, exponent);
  require_mantissa(site, mantissa);
  return std::make_unique<IntegerUniformProjection<AllButSelfPattern>>(site, accumulator, fixed::scaled_weight(mantissa, exponent),
                                                                        checked_delay(site, delay_steps));
}

}  // namespace neuroshard::hw
