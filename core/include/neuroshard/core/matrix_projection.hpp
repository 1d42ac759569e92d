#pragma once
// A projection over a SynapseMatrix with a plasticity rule chosen at compile time, so that the
// per-synapse work is inlined: no virtual call, allocation or branch on the rule per synapse.
#include <algorithm>
#include <concepts>
#include <type_traits>
#include <utility>
#include <vector>

#include "neuroshard/core/error.hpp"
#include "neuroshard/core/projection.hpp"
#include "neuroshard/core/synapse_matrix.hpp"

namespace neuroshard {

// A plasticity rule keeps its own per-synapse / per-target state and is told of every arrival
// (on_pre, with the weight it may change) and of every target spike (on_post).
template <class R>
concept PlasticityRule = requires(R& rule, SynapseMatrix& m, const StepContext& ctx, std::uint32_t k, Index j, float& w) {
  rule.begin_step(m, ctx);
  rule.on_pre(k, j, w, ctx.step);
  rule.on_post(m, j, ctx.step);
};

// The rule of a projection whose weights never change.
struct StaticWeights {
  void begin_step(SynapseMatrix&, const StepContext&) {}
  void on_pre(std::uint32_t, Index, float&, Step) {}
  void on_post(SynapseMatrix&, Index, Step) {}
};

template <PlasticityRule Rule = StaticWeights>
class MatrixProjection final : public ProjectionBase {
 public:
  static constexpr bool plastic = !std::is_same_v<Rule, StaticWeights>;

  MatrixProjection(PopulationBase& source, PopulationBase& target, std::string_view port, SynapseMatrix matrix,
                   Rule rule = {})
      : ProjectionBase(source, target, port), matrix_(std::move(matrix)), rule_(std::move(rule)) {
    if (matrix_.sources() != source.size() || matrix_.targets() != target.size())
      fail_parameter("projection {} -> {}: synapse matrix is {}x{}, expected {}x{} (source size x target size)",
                     source.name(), target.name(), matrix_.sources(), matrix_.targets(), source.size(), target.size());
  }

  SynapseMatrix& matrix() { return matrix_; }
  const SynapseMatrix& matrix() const { return matrix_; }
  Rule& rule() { return rule_; }
  const Rule& rule() const { return rule_; }

  Step max_delay_steps() const override { return matrix_.max_delay_steps(); }
  std::size_t synapse_count() const override { return matrix_.size(); }

  void deliver_pre(const StepContext& ctx) override {
    const bool learn = plastic && ctx.learning;
    if (learn == static_weights_mode_) switch_mode(ctx.step, !learn);
    for (Index s : source_.spikes())
      in_flight_.push_back({s, matrix_.row_begin(s), matrix_.row_end(s), ctx.step});
    if (static_weights_mode_)
      deliver_static(ctx.step);
    else
      deliver_learning(ctx);
  }

  void deliver_post(const StepContext& ctx) override {
    if constexpr (plastic) {
      if (!ctx.learning) return;
      for (Index j : target_.spikes()) rule_.on_post(matrix_, j, ctx.step);
    }
  }

 private:
  // A source spike whose synapses have not all arrived: synapses [next, end) of its row are
  // pending (rows are sorted by delay, so arrivals walk the row in order).
  struct InFlight {
    Index source;
    std::uint32_t next, end;
    Step emitted;
  };

  // Delivery semantics, identical in both modes: the arrivals of one step at one target are
  // summed in emission order (oldest spike first, then the order of the source's spike list)
  // and the sum is added to the target's port.
  //
  // Learning mode walks every in-flight spike at its arrival steps, so the plasticity rule sees
  // each arrival and the weight it delivers is the weight at arrival.
  void deliver_learning(const StepContext& ctx) {
    rule_.begin_step(matrix_, ctx);
    float* __restrict arrivals = arrivals_.data();
    float* __restrict weight = matrix_.weights().data();
    const Index* __restrict target = matrix_.target_ids().data();
    const std::uint16_t* __restrict delay = matrix_.delays().data();
    std::size_t kept = 0;
    for (std::size_t e = head_; e < in_flight_.size(); ++e) {
      InFlight spike = in_flight_[e];
      const auto d = static_cast<std::uint16_t>(ctx.step - spike.emitted);
      const std::uint32_t first = spike.next;
      for (; spike.next < spike.end && delay[spike.next] == d; ++spike.next) {
        const std::uint32_t k = spike.next;
        arrivals[target[k]] += weight[k];
        rule_.on_pre(k, target[k], weight[k], ctx.step);
      }
      events_ += spike.next - first;
      if (spike.next < spike.end) in_flight_[head_ + kept++] = spike;
    }
    in_flight_.resize(head_ + kept);
    flush_arrivals(arrivals);
  }

  // Static mode: weights cannot change before arrival, so a spike's whole row is scattered into
  // a ring of future arrival sums when it is emitted (one contiguous pass, no per-step search).
  void deliver_static(Step now) {
    const std::size_t n = matrix_.targets();
    float* __restrict ring = ring_.data();
    const float* __restrict weight = matrix_.weights().data();
    const Index* __restrict target = matrix_.target_ids().data();
    const std::uint16_t* __restrict delay = matrix_.delays().data();
    std::uint32_t* __restrict arriving = arrival_count_.data();
    const std::size_t slot = static_cast<std::size_t>(now) & ring_mask_;
    const std::size_t groups = static_cast<std::size_t>(matrix_.max_delay_steps()) + 1;
    const std::size_t before_wrap = std::min(groups, ring_mask_ + 1 - slot);
    for (Index s : source_.spikes()) {
      const std::uint32_t first = matrix_.row_begin(s), last = matrix_.row_end(s);
      for (std::uint32_t k = first; k < last; ++k)
        ring[(static_cast<std::size_t>(now + delay[k]) & ring_mask_) * n + target[k]] += weight[k];
      // Events count on arrival, as in learning mode: the size of each delay group goes to the
      // slot of its arrival step (two contiguous passes around the ring's wrap).
      const std::uint32_t* __restrict offset = matrix_.group_offsets(s).data();
      for (std::size_t d = 0; d < before_wrap; ++d) arriving[slot + d] += offset[d + 1] - offset[d];
      for (std::size_t d = before_wrap; d < groups; ++d) arriving[d - before_wrap] += offset[d + 1] - offset[d];
    }
    events_ += std::exchange(arriving[slot], 0u);
    // Keep the list of in-flight spikes (needed only to switch back to learning): drop the ones
    // whose last synapse has arrived.
    while (head_ < in_flight_.size() && in_flight_[head_].emitted + matrix_.max_delay_steps() < now + 1) ++head_;
    if (head_ > 1024 && head_ * 2 > in_flight_.size()) {
      in_flight_.erase(in_flight_.begin(), in_flight_.begin() + static_cast<std::ptrdiff_t>(head_));
      head_ = 0;
    }
    flush_arrivals(ring + (static_cast<std::size_t>(now) & ring_mask_) * n);
  }

  void flush_arrivals(float* __restrict arrivals) {
    float* __restrict port = port_;
    const std::size_t n = matrix_.targets();
    for (std::size_t j = 0; j < n; ++j) {
      port[j] += arrivals[j];
      arrivals[j] = 0.f;
    }
  }

  // Hands the pending arrivals from one delivery mode to the other at the start of step `now`.
  void switch_mode(Step now, bool to_static) {
    const std::size_t n = matrix_.targets();
    const float* weight = matrix_.weights().data();
    const std::uint16_t* delay = matrix_.delays().data();
    if (to_static) {
      if (ring_.empty()) {
        std::size_t slots = 1;
        while (slots < static_cast<std::size_t>(matrix_.max_delay_steps()) + 1) slots *= 2;
        ring_.assign(slots * n, 0.f);
        arrival_count_.assign(slots, 0);
        ring_mask_ = slots - 1;
      }
      for (std::size_t e = head_; e < in_flight_.size(); ++e)
        for (std::uint32_t k = in_flight_[e].next; k < in_flight_[e].end; ++k) {
          const std::size_t slot = static_cast<std::size_t>(in_flight_[e].emitted + delay[k]) & ring_mask_;
          ring_[slot * n + matrix_.target(k)] += weight[k];
          ++arrival_count_[slot];
        }
    } else {
      std::fill(ring_.begin(), ring_.end(), 0.f);
      std::fill(arrival_count_.begin(), arrival_count_.end(), 0);
      std::size_t kept = 0;
      for (std::size_t e = head_; e < in_flight_.size(); ++e) {
        InFlight spike = in_flight_[e];
        spike.next = matrix_.row_begin(spike.source);
        while (spike.next < spike.end && spike.emitted + delay[spike.next] < now) ++spike.next;
        if (spike.next < spike.end) in_flight_[head_ + kept++] = spike;
      }
      in_flight_.resize(head_ + kept);
    }
    static_weights_mode_ = to_static;
  }

  SynapseMatrix matrix_;
  Rule rule_;
  bool static_weights_mode_ = false;
  std::vector<InFlight> in_flight_;  // oldest first, from head_
  std::size_t head_ = 0;
  std::vector<float> arrivals_ = std::vector<float>(matrix_.targets(), 0.f);
  std::vector<float> ring_;  // (power-of-two slots) x targets arrival sums, static mode
  std::vector<std::uint32_t> arrival_count_;  // synapses arriving per slot, static mode
  std::size_t ring_mask_ = 0;
};

}  // namespace neuroshard
