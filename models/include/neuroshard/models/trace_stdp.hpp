#pragma once
// Trace-based STDP as in the reference implementation. Traces are set to 1 on a spike (not
// incremented) and decay exactly, exp(-dt_since / tau):
//   pre-synaptic arrival:  g += w (delivery) ; pre = 1 ; w = clip(w + sign * nu_pre * post1)
//   post-synaptic spike:   w = clip(w + nu_post * pre * post2_before) ; post1 = post2 = 1
// sign = +1 is the reference code; sign = -1 is the original depression of Diehl & Cook.
// Traces live as last-event steps (the pre-synaptic one per delay group: its synapses arrive
// together); decays are read from tables of exp(-n dt / tau), cut to zero
// below 1e-12 (an effect under the resolution of a float weight).
//
// On whole rows (a dense projection with one delay per source) the post-synaptic updates can be
// deferred: a target spike is logged instead of walking its column (one cache line per source),
// and each row applies the logged updates it has not seen when it next arrives, in the order they
// were logged, with the pre-synaptic trace they would have read then (no arrival came between),
// so every weight goes through the same operations as without deferral. settle() applies the rest.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "neuroshard/core/error.hpp"
#include "neuroshard/core/matrix_projection.hpp"

namespace neuroshard::models {

enum class PreTermSign { Potentiate = +1, Depress = -1 };

class TraceStdp {
 public:
  struct Parameters {
    double tau_pre_ms = 20, tau_post1_ms = 20, tau_post2_ms = 40;
    double nu_pre = 1e-4, nu_post = 1e-2;
    double w_min = 0, w_max = 1;
    PreTermSign pre_sign = PreTermSign::Potentiate;
  };

  TraceStdp() : TraceStdp(Parameters{}) {}
  // Validates the parameters (ParameterError naming the bad one).
  explicit TraceStdp(const Parameters& p);

  const Parameters& parameters() const { return p_; }

  // Sizes the per-synapse and per-target state for `m` and tabulates the decays for the time
  // grid's dt (Dense and Sparse call it when they build the projection).
  void attach(const SynapseMatrix& m, const TimeGrid& time);

  // From now on, defer post-synaptic updates to the rows (the projection asks for it before its
  // first learning step when it delivers whole rows).
  void defer_post_to_rows(const SynapseMatrix& m) {
    if (!m.dense_rows())
      fail_parameter("trace STDP: post-synaptic updates can only be deferred to the rows of a dense matrix");
    defer_to_rows_ = true;
  }
  bool defers_post_to_rows() const { return defer_to_rows_; }

  // The pre-synaptic update of one step: w = clip(w + sign * nu_pre * post1 of the target).
  struct PreUpdate {
    const float* __restrict increment;
    float w_min, w_max;
    // std::clamp's result by value (it returns a reference, which keeps a row loop scalar), as
    // add_clipped gives it, the form batched learning uses too.
    void operator()(std::uint32_t, Index j, float& w) const { w = add_clipped(w, increment[j], w_min, w_max); }
  };

  // Before the arrivals of a step: the pre-term increment of every target, sign * nu_pre * post1
  // decayed to now, read from a table of those products that ends in a zero. Only the targets
  // that spiked within the table's length are read again; every other target's increment is that
  // zero, set when it last was. Targets whose increment has reached the zero leave that list once
  // every kPruneEvery steps, so the loop of every step has no branch.
  PreUpdate begin_step(SynapseMatrix&, const StepContext& ctx) {
    if (ctx.step - epoch_ > kRebaseAfter) rebase(ctx.step);
    const Step last_entry = static_cast<Step>(pre_increment_table_.size()) - 1;
    const float* __restrict table = pre_increment_table_.data();
    const Step* __restrict last_post = last_post_.data();
    float* __restrict increment = pre_increment_.data();
    const Index* __restrict recent = recent_.data();
    const std::size_t count = recent_.size();
    for (std::size_t i = 0; i < count; ++i) {
      const Index j = recent[i];
      increment[j] = table[std::min(ctx.step - last_post[j], last_entry)];
    }
    if (ctx.step % kPruneEvery == 0) prune_recent(ctx.step, last_entry);
    return {pre_increment_.data(), w_min_, w_max_};
  }

  // The pre-synaptic updates of steps first .. first + steps - 1 at once (batched learning), as
  // begin_step would give them if no target spikes in between: the table of increments by steps
  // since a target's spike, with `steps` more zeros, and per target where its first step reads
  // (the final zero for a target that has not spiked for the table's length). on_post moves a
  // spiking target's offset to its spike.
  TargetIncrements begin_batch(SynapseMatrix& m, Step first, Step steps) {
    if (first - epoch_ > kRebaseAfter) rebase(first);
    const std::size_t length = pre_increment_table_.size();
    if (batch_table_.size() < length + static_cast<std::size_t>(steps)) {
      batch_table_ = pre_increment_table_;
      batch_table_.resize(length + static_cast<std::size_t>(steps), 0.f);
    }
    const Step last_entry = static_cast<Step>(length) - 1;
    for (Index j = 0; j < m.targets(); ++j)
      batch_offset_[j] = static_cast<std::int32_t>(std::min(first - last_post_[j], last_entry));
    batch_first_ = first;
    batch_steps_ = steps;
    return {batch_table_.data(), batch_offset_.data(), w_min_, w_max_};
  }

  // The synapses of one delay group arrive together, so they share their pre-synaptic trace: groups
  // first .. first + count - 1 (one spike's, delays increasing by one) arrived at t, t + 1, ...
  void on_arrivals(std::size_t first, std::size_t count, Step t) {
    std::int32_t* __restrict arrival = last_arrival_.data() + first;
    const auto step = static_cast<std::int32_t>(t - epoch_);
    for (std::size_t i = 0; i < count; ++i) arrival[i] = step + static_cast<std::int32_t>(i);
  }

  // Row `source` (delay group g) arrives at step t: first the updates deferred to it, then as
  // on_arrivals.
  void on_row_arrival(SynapseMatrix& m, Index source, std::size_t g, Step t) {
    apply_deferred(m, source, g);
    on_arrivals(g, 1, t);
  }

  void on_post(SynapseMatrix& m, Index j, Step t) {
    const double post2 = trace(post2_table_, t - last_post_[j]);
    if (post2 > 0.0) {
      const double scale = p_.nu_post * post2;
      if (defer_to_rows_) {
        post_log_.push_back({t, j, scale});
      } else {
        float* __restrict w = m.weights().data();
        const auto column = m.column(j);
        const std::uint32_t* __restrict group = column_group_.data() + m.column_begin(j);
        for (std::size_t c = 0; c < column.size(); ++c)
          w[column[c]] = potentiated(w[column[c]], scale, trace(pre_table_, t - group_arrival_step(group[c])));
      }
    }
    last_post_[j] = t;
    if (t >= batch_first_ && t + 1 < batch_first_ + batch_steps_) batch_offset_[j] = static_cast<std::int32_t>(batch_first_ - t);
    if (!is_recent_[j]) {
      is_recent_[j] = 1;
      recent_.push_back(j);
    }
    if (post_log_.size() >= kMaxDeferred) settle(m);
  }

  // Applies every deferred update to every row (the partition calls it at the end of each run, so
  // that weights read between runs are current).
  void settle(SynapseMatrix& m) {
    if (post_log_.empty()) return;
    for (Index s = 0; s < m.sources(); ++s) apply_deferred(m, s, m.group_of_synapse(m.row_begin(s)));
    post_log_.clear();
  }

  // Drops the targets whose increment is the table's final zero (it stays so until they spike).
  void prune_recent(Step now, Step last_entry) {
    std::erase_if(recent_, [&](Index j) {
      if (now - last_post_[j] < last_entry) return false;
      is_recent_[j] = 0;
      return true;
    });
  }

  // Trace values now, for inspection and tests.
  double pre_trace(const SynapseMatrix& m, std::uint32_t k, Step now) const {
    return trace(pre_table_, now - group_arrival_step(m.group_of_synapse(k)));
  }
  double post1_trace(Index j, Step now) const { return trace(post1_table_, now - last_post_[j]); }
  double post2_trace(Index j, Step now) const { return trace(post2_table_, now - last_post_[j]); }

 private:
  static constexpr Step kNever = INT64_MIN / 4;
  // Arrival steps are stored as 32-bit offsets from an epoch (half the memory traffic of the
  // hot loop); the epoch moves forward long before an offset could overflow.
  static constexpr std::int32_t kNeverArrived = INT32_MIN;
  static constexpr Step kRebaseAfter = Step{1} << 30;

  static constexpr Step kPruneEvery = 64;  // steps between two prunings of the recent targets

  // Deferred updates kept before they are applied all at once.
  static constexpr std::size_t kMaxDeferred = std::size_t{1} << 14;

  Step group_arrival_step(std::size_t g) const {
    const std::int32_t a = last_arrival_[g];
    return a == kNeverArrived ? kNever : epoch_ + a;
  }

  // The post-synaptic update: w + nu_post * post2_before * pre, clipped.
  float potentiated(float w, double scale, double pre) const {
    return std::clamp(static_cast<float>(w + scale * pre), w_min_, w_max_);
  }

  // The logged updates row `source` (group g) has not seen: those since its last arrival (a spike
  // logged in the step of an arrival came after it; the log holds nothing from before a settle).
  void apply_deferred(SynapseMatrix& m, Index source, std::size_t g) {
    if (post_log_.empty()) return;
    const Step arrival = group_arrival_step(g);
    if (post_log_.back().step < arrival) return;
    auto e = std::lower_bound(post_log_.begin(), post_log_.end(), arrival,
                              [](const PostSpike& p, Step t) { return p.step < t; });
    // Locals, not members, so that the stores into the row cannot be taken to change them.
    float* __restrict row = m.weights().data() + m.row_begin(source);
    const double* __restrict pre = pre_table_.data();
    const Step zero_entry = static_cast<Step>(pre_table_.size()) - 1;  // every later step reads it
    const float w_min = w_min_, w_max = w_max_;
    for (const PostSpike* __restrict p = &*e, *end = post_log_.data() + post_log_.size(); p != end; ++p) {
      const double trace_then = pre[std::min(p->step - arrival, zero_entry)];  // p->step >= arrival
      row[p->target] = std::clamp(static_cast<float>(row[p->target] + p->scale * trace_then), w_min, w_max);
    }
  }
  void rebase(Step now) {
    const Step shift = now - epoch_ - (Step{1} << 20);
    for (auto& a : last_arrival_)
      if (a != kNeverArrived) a = a - shift < -(Step{1} << 30) ? kNeverArrived : static_cast<std::int32_t>(a - shift);
    epoch_ += shift;
  }

  // exp(-n dt / tau) for every step n until it falls below 1e-12 (~28 time constants), then 0.
  static std::vector<double> decay_table(double tau_ms, double dt_ms, const char* what);
  static double trace(const std::vector<double>& table, Step elapsed) {
    return elapsed >= 0 && elapsed < static_cast<Step>(table.size()) ? table[static_cast<std::size_t>(elapsed)] : 0.0;
  }

  // A table of 28 x 10^5 entries, 22 MB; the reference's time constants take 200-400 steps.
  static constexpr double kMostStepsPerTau = 1e5;

  Parameters p_;
  std::vector<double> pre_table_, post1_table_, post2_table_;
  std::vector<float> pre_increment_table_;  // float(sign * nu_pre * post1_table_[n])
  Step epoch_ = 0;
  float w_min_ = 0.f, w_max_ = 1.f;
  std::vector<std::int32_t> last_arrival_;  // per delay group, steps after epoch_
  std::vector<std::uint32_t> column_group_;  // per synapse in column order: its delay group
  std::vector<Step> last_post_;      // per target neuron
  std::vector<float> pre_increment_;  // per target neuron, this step
  // Batched learning: the increment table with a batch's length of zeros after it, and per target
  // the entry its batch's first step reads.
  std::vector<float> batch_table_;
  std::vector<std::int32_t> batch_offset_;
  Step batch_first_ = 0, batch_steps_ = 0;
  std::vector<Index> recent_;         // targets that spiked less than the increment table's length ago
  std::vector<std::uint8_t> is_recent_;
  // Deferred post-synaptic updates, in the order of the target spikes (so by step).
  struct PostSpike {
    Step step;
    Index target;
    double scale;  // nu_post * post2 just before the spike
  };
  bool defer_to_rows_ = false;
  std::vector<PostSpike> post_log_;
};

static_assert(PlasticityRule<TraceStdp>);
static_assert(RowDeferringRule<TraceStdp>);  // else whole rows would silently update eagerly
static_assert(BatchingRule<TraceStdp>);  // else per-synapse delays would learn step by step

}  // namespace neuroshard::models

namespace neuroshard {
// Compiled into the library (models/src/trace_stdp.cpp), with the library's flags.
extern template class MatrixProjection<models::TraceStdp>;
}  // namespace neuroshard
