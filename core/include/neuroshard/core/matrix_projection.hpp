#pragma once
// A projection over a SynapseMatrix with a plasticity rule chosen at compile time, so that the
// per-synapse work is inlined: no virtual call, allocation or branch on the rule per synapse.
#include <concepts>
#include <type_traits>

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
    if constexpr (plastic) {
      if (ctx.learning) {
        rule_.begin_step(matrix_, ctx);
        deliver<true>(ctx);
        return;
      }
    }
    deliver<false>(ctx);
  }

  void deliver_post(const StepContext& ctx) override {
    if constexpr (plastic) {
      if (!ctx.learning) return;
      for (Index j : target_.spikes()) rule_.on_post(matrix_, j, ctx.step);
    }
  }

 private:
  template <bool learn>
  void deliver(const StepContext& ctx) {
    const Step max_delay = matrix_.max_delay_steps();
    float* __restrict port = port_;
    float* __restrict weight = matrix_.weights().data();
    const Index* __restrict target = matrix_.target_ids().data();
    for (Step d = 0; d <= max_delay && d <= ctx.step; ++d) {
      for (Index s : source_.history().at(ctx.step - d)) {
        const std::uint32_t first = matrix_.group_begin(s, d), last = matrix_.group_end(s, d);
        for (std::uint32_t k = first; k < last; ++k) {
          port[target[k]] += weight[k];
          if constexpr (learn) rule_.on_pre(k, target[k], weight[k], ctx.step);
        }
        events_ += last - first;
      }
    }
  }

  SynapseMatrix matrix_;
  Rule rule_;
};

}  // namespace neuroshard
