#include "neuroshard/hw/fixed_synapses.hpp"

#include <algorithm>
#include <span>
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

// Refuses a mantissa the synapse memory cannot store, naming the first such weight.
void require_stored(const ProjectionSite& site, const IntMatrix& mantissas, int weight_bits) {
  if (weight_bits < 1 || weight_bits > fixed::kWeightMantissaBits)
    fail_parameter("projection {} -> {}: weight_bits must be in 1 .. {}, got {}", site.source.name(), site.target.name(),
                   fixed::kWeightMantissaBits, weight_bits);
  const IntMatrix stored = stored_weights(mantissas, weight_bits);
  const char* sign = weight_sign_of(mantissas) == WeightSign::Mixed ? "mixed-sign"
                     : weight_sign_of(mantissas) == WeightSign::Inhibitory ? "inhibitory" : "excitatory";
  for (Eigen::Index j = 0; j < mantissas.cols(); ++j)
    for (Eigen::Index i = 0; i < mantissas.rows(); ++i)
      if (stored(i, j) != mantissas(i, j))
        fail_parameter("projection {} -> {}: weight mantissa {} (source {}, target {}) cannot be stored in a {} group of "
                       "{} weight bits (it would be stored as {}; hw::stored_weights gives the stored values)",
                       site.source.name(), site.target.name(), mantissas(i, j), i, j, sign, weight_bits, stored(i, j));
}

void require_stored(const ProjectionSite& site, std::int32_t mantissa) {
  require_stored(site, IntMatrix::Constant(1, 1, mantissa), fixed::kWeightMantissaBits);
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

// Per-synapse integer weights and delays. Weights cannot change, so a spike's whole row of
// mantissas is scattered when it is emitted into a ring of future per-step sums (slot = arrival
// step); each step, the sums that arrive now are shifted by the exponent into the compartments'
// accumulators.
class IntegerMatrixProjection final : public ProjectionBase {
 public:
  IntegerMatrixProjection(const ProjectionSite& site, std::int32_t* accumulator, SynapseMatrix matrix, int exponent)
      : ProjectionBase(site.source, site.target, site.port), matrix_(std::move(matrix)), accumulator_(accumulator),
        exponent_(exponent) {
    // The matrix carries each synapse's mantissa as a float, exactly; keep it as an integer.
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
    const int e = exponent_;
    for (std::size_t j = 0; j < n; ++j) {
      accumulate(acc[j], fixed::synaptic_input(now[j], e));
      now[j] = 0;
    }
  }

 private:
  SynapseMatrix matrix_;
  std::vector<std::int32_t> weights_;
  std::int32_t* accumulator_;
  int exponent_;
  AlignedVector<std::int32_t> ring_;     // (power-of-two slots) x targets, mantissa sums
  std::vector<std::uint64_t> arrivals_;  // synapses arriving per slot
  std::size_t ring_mask_ = 0;
};

// One mantissa and one delay for every synapse; the pattern decides the targets and how many
// of a step's spikes each receives.
template <class Pattern>
class IntegerUniformProjection final : public ProjectionBase {
 public:
  IntegerUniformProjection(const ProjectionSite& site, std::int32_t* accumulator, std::int32_t mantissa, int exponent,
                           Step delay)
      : ProjectionBase(site.source, site.target, site.port), mantissa_(mantissa), exponent_(exponent), delay_(delay),
        accumulator_(accumulator) {}

  Step max_delay_steps() const override { return delay_; }
  std::size_t synapse_count() const override { return Pattern::synapses(source_.size()); }
  void deliver_pre(const StepContext& ctx) override {
    if (ctx.step < delay_) return;
    const auto spikes = source_.history().at(ctx.step - delay_);
    if (!spikes.empty()) events_ += Pattern::deliver(accumulator_, target_.size(), spikes, mantissa_, exponent_);
  }

 private:
  std::int32_t mantissa_;
  int exponent_;
  Step delay_;
  std::int32_t* accumulator_;
};

// Source i reaches target i only: one mantissa per target and step.
struct OneToOnePattern {
  static std::size_t synapses(std::size_t n) { return n; }
  static std::uint64_t deliver(std::int32_t* acc, std::size_t, std::span<const Index> spikes, std::int32_t m, int e) {
    const std::int32_t input = fixed::synaptic_input(m, e);
    for (Index s : spikes) accumulate(acc[s], input);
    return spikes.size();
  }
};

// A step's k spikes reach every target k times, less once for a target that spiked itself: two
// sums, shifted once each (the shift of a negative exponent is not linear).
struct AllButSelfPattern {
  static std::size_t synapses(std::size_t n) { return n * (n - 1); }
  static std::uint64_t deliver(std::int32_t* __restrict acc, std::size_t n, std::span<const Index> spikes, std::int32_t m,
                               int e) {
    const auto k = static_cast<std::int32_t>(spikes.size());
    const std::int32_t all = fixed::synaptic_input(static_cast<std::int32_t>(static_cast<std::uint32_t>(k) * static_cast<std::uint32_t>(m)), e);
    const std::int32_t but_self =
        fixed::synaptic_input(static_cast<std::int32_t>(static_cast<std::uint32_t>(k - 1) * static_cast<std::uint32_t>(m)), e);
    for (std::size_t j = 0; j < n; ++j) accumulate(acc[j], all);
    for (Index s : spikes) accumulate(acc[s], static_cast<std::int32_t>(static_cast<std::uint32_t>(but_self) - static_cast<std::uint32_t>(all)));
    return static_cast<std::uint64_t>(k) * (n - 1);
  }
};

}  // namespace

WeightSign weight_sign_of(const IntMatrix& weights) {
  if (weights.size() == 0 || weights.minCoeff() >= 0) return WeightSign::Excitatory;
  return weights.maxCoeff() <= 0 ? WeightSign::Inhibitory : WeightSign::Mixed;
}

IntMatrix stored_weights(const IntMatrix& weights, int weight_bits) {
  if (weight_bits < 1 || weight_bits > fixed::kWeightMantissaBits)
    fail_parameter("weight_bits must be in 1 .. {}, got {}", fixed::kWeightMantissaBits, weight_bits);
  const WeightSign sign = weight_sign_of(weights);
  const int dropped = fixed::kWeightMantissaBits - weight_bits + (sign == WeightSign::Mixed ? 1 : 0);
  const auto keep = [dropped](std::int32_t magnitude) { return (magnitude >> dropped) << dropped; };  // floor
  IntMatrix stored(weights.rows(), weights.cols());
  for (Eigen::Index k = 0; k < weights.size(); ++k) {
    const std::int32_t w = weights.data()[k];
    stored.data()[k] = sign == WeightSign::Inhibitory ? -keep(std::clamp(-w, 0, 255))
                       : sign == WeightSign::Excitatory ? keep(std::clamp(w, 0, 255))
                                                        : keep(std::clamp(w, -256, 255));
  }
  return stored;
}

std::unique_ptr<ProjectionBase> FixedDense::build(const ProjectionSite& site) const {
  std::int32_t* accumulator = accumulator_of(site);
  require_exponent(site, exponent);
  const auto sources = static_cast<Eigen::Index>(site.source.size()), targets = static_cast<Eigen::Index>(site.target.size());
  if (mantissas.rows() != sources || mantissas.cols() != targets)
    fail_parameter("projection {} -> {}: mantissas is {}x{}, expected {}x{} (source size x target size)",
                   site.source.name(), site.target.name(), mantissas.rows(), mantissas.cols(), sources, targets);
  require_stored(site, mantissas, weight_bits);
  const bool per_synapse = delay_steps.size() > 0;
  if (per_synapse && (delay_steps.rows() != sources || delay_steps.cols() != targets))
    fail_parameter("projection {} -> {}: delay_steps is {}x{}, expected {}x{}", site.source.name(), site.target.name(),
                   delay_steps.rows(), delay_steps.cols(), sources, targets);
  const std::uint16_t uniform = checked_delay(site, uniform_delay_steps);
  std::vector<Synapse> synapses;
  synapses.reserve(static_cast<std::size_t>(mantissas.size()));
  for (Eigen::Index i = 0; i < sources; ++i)
    for (Eigen::Index j = 0; j < targets; ++j)
      synapses.push_back({static_cast<Index>(i), static_cast<Index>(j), static_cast<float>(mantissas(i, j)),
                          per_synapse ? checked_delay(site, delay_steps(i, j)) : uniform});
  return std::make_unique<IntegerMatrixProjection>(
      site, accumulator, SynapseMatrix(site.source.size(), site.target.size(), synapses), exponent);
}

std::unique_ptr<ProjectionBase> FixedOneToOne::build(const ProjectionSite& site) const {
  std::int32_t* accumulator = accumulator_of(site);
  require_equal_sizes("one-to-one", site);
  require_exponent(site, exponent);
  require_stored(site, mantissa);
  return std::make_unique<IntegerUniformProjection<OneToOnePattern>>(site, accumulator, mantissa, exponent,
                                                                      checked_delay(site, delay_steps));
}

std::unique_ptr<ProjectionBase> FixedAllToAllButSelf::build(const ProjectionSite& site) const {
  std::int32_t* accumulator = accumulator_of(site);
  require_equal_sizes("all-to-all-but-self", site);
  require_exponent(site, exponent);
  require_stored(site, mantissa);
  return std::make_unique<IntegerUniformProjection<AllButSelfPattern>>(site, accumulator, mantissa, exponent,
                                                                        checked_delay(site, delay_steps));
}

}  // namespace neuroshard::hw
