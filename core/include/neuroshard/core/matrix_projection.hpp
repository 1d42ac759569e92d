#pragma once
// A projection over a SynapseMatrix with a plasticity rule chosen at compile time, so that the
// per-synapse work is inlined: no virtual call, allocation or branch on the rule per synapse.
#include <algorithm>
#include <array>
#include <bit>
#include <concepts>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <utility>
#include <vector>

#include "neuroshard/core/aligned_vector.hpp"
#include "neuroshard/core/error.hpp"
#include "neuroshard/core/projection.hpp"
#include "neuroshard/core/synapse_matrix.hpp"

namespace neuroshard {

// A plasticity rule keeps its own per-synapse / per-target state. At a learning step with
// arrivals, begin_step returns the pre-synaptic update of that step, called as update(k, j, w)
// for every arriving synapse k onto target j right after k has delivered its weight w (which the
// update may change); on_arrivals(g, count, step) tells that the delay groups g .. g + count - 1
// (the synapses of one source with one delay each, SynapseMatrix::group_index, delays increasing by
// one) arrived at steps step .. step + count - 1; on_post(m, j, step) tells of every target spike.
// Arrivals are told in batches, each group's in emission order, at the latest before the next
// on_post call and at settle(): a rule reads them there, not at the arrival steps.
// An update may depend on its synapse, its target and the step, not on the updates before it in
// the step: whole rows interleave the updates of up to four rows.
template <class R>
concept PlasticityRule = requires(R& rule, SynapseMatrix& m, const StepContext& ctx, std::size_t g, std::size_t count,
                                  std::uint32_t k, Index j, float& w) {
  rule.begin_step(m, ctx)(k, j, w);
  rule.on_arrivals(g, count, ctx.step);
  rule.on_post(m, j, ctx.step);
};

// Optionally, a rule can defer its post-synaptic updates to whole rows (dense rows, one delay per
// source): instead of walking a column of the matrix at each target spike, it applies what a row
// has not seen when the row next arrives (on_row_arrival, in place of on_arrivals), and everything
// at settle(), which the partition calls at the end of every run. Weights are then current
// between runs and at every arrival, which is where they are read.
template <class R>
concept RowDeferringRule = PlasticityRule<R> && requires(R& rule, SynapseMatrix& m, Index s, std::size_t g, Step t) {
  rule.defer_post_to_rows(m);
  rule.on_row_arrival(m, s, g, t);
  rule.settle(m);
};

// w + increment clipped to [w_min, w_max] (w_min <= w_max), as a max then a min: one instruction
// each, where std::clamp's nested conditional compiles to a compare and a branch.
inline float add_clipped(float w, float increment, float w_min, float w_max) {
  const float v = w + increment;
  const float above_min = v < w_min ? w_min : v;
  return w_max < above_min ? w_max : above_min;
}

// Eight floats as one value (GCC's and Clang's vector extension): its arithmetic and comparisons
// are the scalar IEEE operations lane by lane, so the same bits as eight scalar ones. Only local
// to functions: as a parameter or result it would be passed differently with and without AVX.
using Float8 = float __attribute__((vector_size(32)));
inline constexpr std::uint32_t kFloat8Lanes = 8;

// The pre-synaptic updates of a batch of steps when a rule's update of an arriving synapse is
// w = add_clipped(w, increment, w_min, w_max) with an increment that depends on the step and the
// target only, read from a table along which a target's steps run: the increment of an arrival
// at the batch's step `slot` onto j is table[offset[j] + slot] (never read below the table).
// A decaying trace is one table that every target reads from the steps since its last spike on,
// so a batch costs one offset per target, not one increment per target and step.
struct TargetIncrements {
  const float* table;
  const std::int32_t* offset;  // per target
  float w_min, w_max;
  float at(Index j, Step slot) const { return table[offset[j] + slot]; }
};

// Optionally, a rule whose updates have that form gives them for several steps at once:
// begin_batch(m, first, steps) returns them for steps first .. first + steps - 1 as they are if no
// target spikes; on_post(m, j, t) then corrects target j's offset for the steps after t. The update
// begin_step returns for one step must be the same. Learning delivery can then walk each spike's
// synapses for a whole batch of steps in one contiguous pass (MatrixProjection, batched learning).
template <class R>
concept BatchingRule = PlasticityRule<R> && requires(R& rule, SynapseMatrix& m, Step t) {
  { rule.begin_batch(m, t, t) } -> std::same_as<TargetIncrements>;
};

// `base` as it is, for the compiler too: it then indexes the shifted base directly, where it
// would add the shift to every index (one instruction a synapse in the hot loops).
template <class T>
inline T* index_from(T* base) {
  asm("" : "+r"(base));
  return base;
}

// The rule of a projection whose weights never change.
struct StaticWeights {
  struct NoUpdate {
    void operator()(std::uint32_t, Index, float&) const {}
  };
  NoUpdate begin_step(SynapseMatrix&, const StepContext&) { return {}; }
  void on_arrivals(std::size_t, std::size_t, Step) {}
  void on_post(SynapseMatrix&, Index, Step) {}
};

template <PlasticityRule Rule = StaticWeights>
class MatrixProjection final : public ProjectionBase {
 public:
  static constexpr bool plastic = !std::is_same_v<Rule, StaticWeights>;
  static constexpr bool defers_to_rows = RowDeferringRule<Rule>;
  static constexpr bool batches = BatchingRule<Rule>;

  MatrixProjection(PopulationBase& source, PopulationBase& target, std::string_view port, SynapseMatrix matrix,
                   Rule rule = {});

  SynapseMatrix& matrix() { return matrix_; }
  const SynapseMatrix& matrix() const { return matrix_; }
  Rule& rule() { return rule_; }
  const Rule& rule() const { return rule_; }

  Step max_delay_steps() const override { return matrix_.max_delay_steps(); }
  std::size_t synapse_count() const override { return matrix_.size(); }

  // Whole-row delivery: when every source reaches every target, in target order, with one delay
  // per source (a dense projection whose delays are per source, not per synapse), a spike
  // delivers its row as one contiguous, vectorised pass. The sums, the order they are formed in
  // and the plasticity rule's updates are those of the synapse-by-synapse path, which stays
  // selectable for comparison before the first step.
  bool delivers_whole_rows() const { return whole_rows_; }
  void set_whole_row_delivery(bool on) {
    if (first_step_ != kNotYet)
      fail_parameter("projection {} -> {}: the delivery path can only be chosen before the first step", source_.name(),
                     target_.name());
    if (on && row_delay_.empty())
      fail_parameter("projection {} -> {}: whole-row delivery needs every source connected to every target with one "
                     "delay per source", source_.name(), target_.name());
    whole_rows_ = on;
  }

  // Batched learning (a BatchingRule over a matrix where every source reaches every target once,
  // not delivered as whole rows): the default where possible; the step-by-step path stays
  // selectable for comparison before the first step. Both give the same bits.
  bool batches_learning() const { return batches && batched_learning_ && !whole_rows_; }
  void set_batched_learning(bool on) {
    if (first_step_ != kNotYet)
      fail_parameter("projection {} -> {}: the learning path can only be chosen before the first step", source_.name(),
                     target_.name());
    if (on && !(batches && batchable_))
      fail_parameter("projection {} -> {}: batched learning needs a rule with per-target increments and every "
                     "source connected to every target once, with the largest target id and delay in steps in 16 bits "
                     "together ({} targets, delays up to {} steps)",
                     source_.name(), target_.name(), matrix_.targets(), matrix_.max_delay_steps());
    batched_learning_ = on;
  }

  // Asks the caches for the whole weight matrix: a hint, which changes no result. It pays before a
  // run that reads most rows of a matrix left in main memory (in an ensemble query each expert's
  // matrix has been evicted by the others'): one sequential stream instead of a first miss per row.
  void prefetch_weights() const {
    constexpr std::size_t kLine = 64 / sizeof(float);
    const auto w = matrix_.weights();
    for (std::size_t k = 0; k < w.size(); k += kLine) __builtin_prefetch(w.data() + k, 0, 1);
  }

  void deliver_pre(const StepContext& ctx) override;
  void deliver_post(const StepContext& ctx) override;
  void settle() override;

 private:
  // Learning mode: the source spikes in flight from in_flight_head_ on, oldest first. A spike of
  // source s emitted at step t is kept as s * (max_delay + 1) - t: the delay group it delivers at
  // step `now` is that plus now. Its delay groups below `told` are known to the rule as arrived (or
  // arrived before learning mode, so never will be).
  struct InFlight {
    Step group_at_zero;
    Step emitted;
    Step told;
  };
  Index source_of(const InFlight& spike) const {
    return static_cast<Index>((spike.group_at_zero + spike.emitted) / (matrix_.max_delay_steps() + 1));
  }

  // Delivery semantics, identical in both modes: the arrivals of one step at one target are
  // summed in emission order (oldest spike first, then the order of the source's spike list,
  // then the order of the source's row) and the sum is added to the target's port.
  //
  // Learning mode keeps the source spikes of the last max_delay steps in flight, oldest first (a
  // spike emitted d steps ago delivers its delay group d), so the plasticity rule sees each
  // arrival and the weight it delivers is the weight at arrival.
  void deliver_learning(const StepContext& ctx) {
    float* __restrict arrivals = arrivals_.data();
    learned_through_ = ctx.step;
    admit_spikes(ctx.step);
    if (in_flight_head_ < in_flight_.size()) {  // else nothing is in flight
      auto update = rule_.begin_step(matrix_, ctx);
      const std::size_t count = collect_arrivals(ctx.step);
      float* __restrict weight = matrix_.weights().data();
      const Index* __restrict target = matrix_.target_ids().data();
      const std::uint32_t* __restrict arriving = arriving_.data();
      const auto deliver = [&](std::uint32_t k) {
        const Index j = target[k];
        float w = weight[k];
        arrivals[j] += w;
        update(k, j, w);
        weight[k] = w;
      };
      std::size_t i = 0;
      for (; i + 4 <= count; i += 4) {
        // Four arrivals a pass, in list order: the loop is bound by its instruction count, and a
        // pass of four has one loop test. The synapses of one step lie in ~a hundred rows across
        // the matrix: ask for the weight and target of one kPrefetch arrivals ahead (the list has
        // that much slack); a group holds ~4 synapses, mostly in one cache line, so once a pass.
        __builtin_prefetch(weight + arriving[i + kPrefetch]);
        __builtin_prefetch(target + arriving[i + kPrefetch]);
        deliver(arriving[i]);
        deliver(arriving[i + 1]);
        deliver(arriving[i + 2]);
        deliver(arriving[i + 3]);
      }
      for (; i < count; ++i) deliver(arriving[i]);
      events_ += count;
    }
    flush_arrivals(arrivals);
  }

  // Batched learning mode. At the first step of a batch, each spike in flight delivers, in one
  // contiguous pass over its row, the synapses that arrive within the batch, into the sums of the
  // batch's steps and with the rule's increments of those steps; a spike emitted later in the
  // batch does the same for its own arrivals when it is emitted. The sums of one step and target
  // still form in emission order, and each synapse's arrivals come in order, so the bits are those
  // of the step-by-step path. What a target's spike changes (its column's weights, its increments
  // after the spike) is put right at the spike: the column's arrivals after it are undone from the
  // log of the weights they found and redone (post_in_batch). At settle the arrivals beyond the
  // last delivered step are undone. A batch cut short by a settle makes the next one as short, so
  // that stepping one step a run does no extra work; completed batches double the length again.
  struct BatchRange {
    Index source;
    Step emitted;
    std::uint32_t first, last;  // synapses [first, last) of the source's row
    std::uint32_t logged;       // where synapse `first`'s weight before its arrival is in the log
  };
  struct Affected {
    std::uint32_t synapse, logged, slot;
  };

  void deliver_learning_batched(const StepContext& ctx) {
    const Step now = ctx.step;
    const bool fresh = now >= batch_end_ || now != learned_through_ + 1;
    learned_through_ = now;
    admit_spikes(now);
    if (fresh) {
      if (batch_offset_.size() != matrix_.size()) allocate_batches();  // at the first learning step
      if (now == batch_end_) batch_length_ = std::min(2 * batch_length_, kBatchSteps);
      batch_begin_ = now;
      batch_end_ = now + batch_length_;
      if constexpr (batches) increments_ = rule_.begin_batch(matrix_, now, batch_length_);
      ranges_.clear();
      logged_ = 0;
      for (std::size_t i = in_flight_head_; i < in_flight_.size(); ++i)
        deliver_range(source_of(in_flight_[i]), in_flight_[i].emitted, now);
    } else {
      for (Index s : source_.spikes()) deliver_range(s, now, now);
    }
    flush_arrivals(batch_sums_.data() + (static_cast<std::size_t>(now - batch_begin_) << target_bits_));
  }

  // The synapses of a spike of `source` emitted at `emitted` that arrive from step `from` to the
  // batch's end.
  void deliver_range(Index source, Step emitted, Step from) {
    const std::uint32_t first = matrix_.group_begin(source, from - emitted);
    const std::uint32_t last = batch_end_ - emitted > matrix_.max_delay_steps()
                                   ? matrix_.row_end(source)
                                   : matrix_.group_begin(source, batch_end_ - emitted);
    if (first == last) return;
    const std::size_t count = last - first;
    if (log_.size() < logged_ + count) log_.resize(2 * (logged_ + count));
    ranges_.push_back({source, emitted, first, last, static_cast<std::uint32_t>(logged_)});
    // Synapse k of a spike emitted at the batch's first step lands at batch_offset_[k] = delay <<
    // target_bits_ | target in the sums of the batch (a row of 2^target_bits_ per step), and its
    // increment is the table's entry at its target's offset + delay; one emitted `emitted` lands
    // (emitted - batch_begin) steps later.
    const std::ptrdiff_t slot_shift = emitted - batch_begin_;
    const unsigned bits = target_bits_;
    const std::size_t target_mask = (std::size_t{1} << bits) - 1;
    const std::uint16_t* __restrict offset = batch_offset_.data();
    float* __restrict weight = matrix_.weights().data();
    float* __restrict sums = index_from(batch_sums_.data() + slot_shift * (std::ptrdiff_t{1} << bits));
    const float* __restrict table = index_from(increments_.table + slot_shift);
    const std::int32_t* __restrict target_offset = increments_.offset;
    float* __restrict log = log_.data() + logged_ - first;
    const float w_min = increments_.w_min, w_max = increments_.w_max;
    const auto increment_of = [&](std::size_t at) {
      return table[target_offset[at & target_mask] + static_cast<std::ptrdiff_t>(at >> bits)];
    };
    // Eight arrivals a pass: their sums and increments one by one, their weights read, logged,
    // clipped and written back as one vector, each lane its own synapse's arithmetic (so the same
    // bits): a quarter fewer instructions than scalar passes. Pointers step through the row, since
    // 32-bit indices k + lane would be worked out lane by lane.
    Float8 w_min8, w_max8;
    for (std::uint32_t lane = 0; lane < kFloat8Lanes; ++lane) {
      w_min8[lane] = w_min;
      w_max8[lane] = w_max;
    }
    const std::uint32_t vector_end = last - count % kFloat8Lanes;
    const std::uint16_t* __restrict offset_at = offset + first;
    float* __restrict weight_at = weight + first;
    float* __restrict log_at = log + first;
    for (; weight_at != weight + vector_end; offset_at += kFloat8Lanes, weight_at += kFloat8Lanes, log_at += kFloat8Lanes) {
      Float8 w, increment;
      std::memcpy(&w, weight_at, sizeof w);
      std::memcpy(log_at, &w, sizeof w);
      for (std::uint32_t lane = 0; lane < kFloat8Lanes; ++lane) {
        const std::size_t at = offset_at[lane];
        sums[at] += weight_at[lane];
        increment[lane] = increment_of(at);
      }
      w += increment;  // add_clipped, lane by lane
      w = w < w_min8 ? w_min8 : w;
      w = w_max8 < w ? w_max8 : w;
      std::memcpy(weight_at, &w, sizeof w);
    }
    for (std::uint32_t k = vector_end; k < last; ++k) {
      const std::size_t at = offset[k];
      const float w = weight[k];
      log[k] = w;
      sums[at] += w;
      weight[k] = add_clipped(w, increment_of(at), w_min, w_max);
    }
    logged_ += count;
    events_ += count;
  }

  // Target j spiked at step t: its synapses' arrivals after t in this batch are undone (the latest
  // first, so each weight ends at what its first such arrival found), the rule sees the spike, and
  // they are redone in order with the weights and increments that follow it.
  void post_in_batch(Index j, Step t) {
    if (t + 1 >= batch_end_) {
      rule_.on_post(matrix_, j, t);
      return;
    }
    // A range holds its spike's arrivals from its first step (at most t) to the batch's end, so
    // the synapse onto j is affected when it arrives after t. Without a branch: about a third are.
    const std::uint32_t* __restrict column = matrix_.column(j).data();
    const std::uint16_t* __restrict delay = column_delay_.data() + static_cast<std::size_t>(j) * matrix_.sources();
    // Ranges are in emission order: skip those whose spikes have all arrived by t.
    const auto arriving = std::partition_point(ranges_.begin(), ranges_.end(), [&](const BatchRange& r) {
      return r.emitted + matrix_.max_delay_steps() <= t;
    });
    affected_.resize(static_cast<std::size_t>(ranges_.end() - arriving));
    std::size_t count = 0;
    for (const BatchRange& r : std::span(arriving, ranges_.end())) {
      const Step arrival = r.emitted + delay[r.source];
      const std::uint32_t k = column[r.source];  // the source's one synapse onto j
      affected_[count] = {k, r.logged + (k - r.first), static_cast<std::uint32_t>(arrival - batch_begin_)};
      count += static_cast<std::size_t>(arrival > t && arrival < batch_end_);
    }
    affected_.resize(count);
    float* weight = matrix_.weights().data();
    for (auto a = affected_.rbegin(); a != affected_.rend(); ++a) weight[a->synapse] = log_[a->logged];
    rule_.on_post(matrix_, j, t);
    for (Step slot = t + 1 - batch_begin_; slot < batch_length_; ++slot) batch_sums_[(static_cast<std::size_t>(slot) << target_bits_) + j] = 0.f;
    for (const Affected& a : affected_) {
      const float w = weight[a.synapse];
      log_[a.logged] = w;
      batch_sums_[(static_cast<std::size_t>(a.slot) << target_bits_) + j] += w;
      weight[a.synapse] = add_clipped(w, increments_.at(j, a.slot), increments_.w_min, increments_.w_max);
    }
  }

  // Undoes the arrivals after step `through`, latest first, and ends the batch. Rows are sorted by
  // delay, so in each range those are a tail.
  void undo_beyond(Step through) {
    if (batch_end_ == kNotYet) return;
    float* weight = matrix_.weights().data();
    const std::uint16_t* delay = matrix_.delays().data();
    for (auto r = ranges_.rbegin(); r != ranges_.rend(); ++r)
      for (std::uint32_t k = r->last; k-- > r->first && r->emitted + delay[k] > through;) {
        weight[k] = log_[r->logged + (k - r->first)];
        --events_;
      }
    if (through + 1 < batch_end_) batch_length_ = std::max<Step>(1, through + 1 - batch_begin_);
    ranges_.clear();
    logged_ = 0;
    std::fill(batch_sums_.begin(), batch_sums_.end(), 0.f);
    batch_end_ = kNotYet;
  }

  // Whole rows, learning mode: a spike joins the list of its arrival step when it is emitted
  // (lists fill in emission order, so each is oldest spike first, as in_flight_ is) and delivers
  // its row at that step with the weights of that step.
  void deliver_learning_rows(const StepContext& ctx) {
    const std::size_t n = matrix_.targets();
    for (Index s : source_.spikes())
      row_arrivals_[static_cast<std::size_t>(ctx.step + row_delay_[s]) & ring_mask_].push_back(s);
    auto& arriving = row_arrivals_[static_cast<std::size_t>(ctx.step) & ring_mask_];
    float* __restrict arrivals = arrivals_.data();
    if (!arriving.empty()) {
      auto update = rule_.begin_step(matrix_, ctx);
      float* weights = matrix_.weights().data();
      for (Index s : arriving) {
        const std::size_t group = matrix_.group_index(s, row_delay_[s]);
        if constexpr (defers_to_rows)
          rule_.on_row_arrival(matrix_, s, group, ctx.step);
        else
          rule_.on_arrivals(group, 1, ctx.step);
      }
      std::size_t r = 0;
      for (; r + 4 <= arriving.size(); r += 4)
        deliver_four_rows(arrivals, weights, matrix_.row_begin(arriving[r]), matrix_.row_begin(arriving[r + 1]),
                          matrix_.row_begin(arriving[r + 2]), matrix_.row_begin(arriving[r + 3]),
                          static_cast<Index>(n), update);
      for (; r < arriving.size(); ++r)
        deliver_row(arrivals, weights, matrix_.row_begin(arriving[r]), static_cast<Index>(n), update);
      events_ += arriving.size() * n;
      arriving.clear();
    }
    flush_arrivals(arrivals);
  }

  // One row: each weight to its target's sum, then the rule's update of it. The update comes by
  // value so that its pointers stay in registers and the loop vectorises.
  template <class Update>
  static void deliver_row(float* __restrict arrivals, float* weights, std::uint32_t first, Index n,
                          const Update update) {
    float* __restrict weight = weights + first;
    for (Index j = 0; j < n; ++j) {  // 32-bit like the rule's target ids, so no index can wrap
      float w = weight[j];
      arrivals[j] += w;
      update(first + j, j, w);
      weight[j] = w;
    }
  }

  // Four rows in one pass: each target's sum takes the first row's weight, then the second's and so
  // on, as four passes would (the same order, so the same bits), with a quarter of the sums' loads
  // and stores. An update depends only on its synapse and target, so interleaving rows leaves it
  // alone.
  template <class Update>
  static void deliver_four_rows(float* __restrict arrivals, float* weights, std::uint32_t f0, std::uint32_t f1,
                                std::uint32_t f2, std::uint32_t f3, Index n, const Update update) {
    float* __restrict weight0 = weights + f0;
    float* __restrict weight1 = weights + f1;
    float* __restrict weight2 = weights + f2;
    float* __restrict weight3 = weights + f3;
    for (Index j = 0; j < n; ++j) {
      float w0 = weight0[j], w1 = weight1[j], w2 = weight2[j], w3 = weight3[j];
      arrivals[j] = (((arrivals[j] + w0) + w1) + w2) + w3;
      update(f0 + j, j, w0);
      update(f1 + j, j, w1);
      update(f2 + j, j, w2);
      update(f3 + j, j, w3);
      weight0[j] = w0;
      weight1[j] = w1;
      weight2[j] = w2;
      weight3[j] = w3;
    }
  }

  // Whole rows, static mode: as in learning mode, a spike joins the list of its arrival step and
  // its row is added then, into the one buffer of this step's sums, which stays in the L1 cache (a
  // ring of future sums, one per step of delay, does not); the weights cannot change in between.
  void deliver_static_rows(Step now) {
    const std::size_t n = matrix_.targets();
    for (Index s : source_.spikes())
      row_arrivals_[static_cast<std::size_t>(now + row_delay_[s]) & ring_mask_].push_back(s);
    auto& arriving = row_arrivals_[static_cast<std::size_t>(now) & ring_mask_];
    float* __restrict sums = arrivals_.data();
    if (!arriving.empty()) {
      const float* weights = matrix_.weights().data();
      // Four rows a pass, as in learning mode (deliver_four_rows).
      std::size_t r = 0;
      for (; r + 4 <= arriving.size(); r += 4) {
        const float* __restrict w0 = weights + matrix_.row_begin(arriving[r]);
        const float* __restrict w1 = weights + matrix_.row_begin(arriving[r + 1]);
        const float* __restrict w2 = weights + matrix_.row_begin(arriving[r + 2]);
        const float* __restrict w3 = weights + matrix_.row_begin(arriving[r + 3]);
        for (std::size_t j = 0; j < n; ++j) sums[j] = (((sums[j] + w0[j]) + w1[j]) + w2[j]) + w3[j];
      }
      for (; r < arriving.size(); ++r) {
        const float* __restrict weight = weights + matrix_.row_begin(arriving[r]);
        for (std::size_t j = 0; j < n; ++j) sums[j] += weight[j];
      }
      events_ += arriving.size() * n;
      arriving.clear();
    }
    flush_arrivals(sums);
  }

  // Lists the synapses arriving at step `now`, in delivery order, in arriving_ and returns how
  // many. One flat list keeps the delivery loop free of short, unpredictable per-group loops: each
  // group is written as a fixed block of consecutive ids and the list advances by the group's size.
  std::size_t collect_arrivals(Step now) {
    const std::uint32_t* __restrict boundary = matrix_.group_offsets(0).data();
    // Room for the largest possible step: every spike in flight delivering a largest group.
    const std::size_t bound = (in_flight_.size() - in_flight_head_) * largest_group_ + kBlock + kPrefetch;
    if (arriving_.size() < bound) arriving_.resize(bound);
    std::uint32_t* __restrict out = arriving_.data();
    std::size_t count = 0;
    const InFlight* __restrict flight = in_flight_.data();
    const std::size_t end = in_flight_.size();
    for (std::size_t i = in_flight_head_; i < end; ++i) {
      const std::size_t g = static_cast<std::size_t>(flight[i].group_at_zero + now);
      const std::uint32_t first = boundary[g], size = boundary[g + 1] - first;
      write_consecutive(out + count, first, size);
      count += size;
    }
    return count;
  }

  // out[0, size) = first, first + 1, ...: one fixed block of kBlock values (one or two vector
  // stores, no loop to mispredict for the usual small group), then the rest if any. The block is
  // a GCC/Clang vector type because the vectoriser leaves the equivalent loop scalar here.
  static void write_consecutive(std::uint32_t* out, std::uint32_t first, std::uint32_t size) {
    using Block = std::uint32_t __attribute__((vector_size(kBlock * sizeof(std::uint32_t))));
    const Block block = first + Block{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};
    std::memcpy(out, &block, sizeof block);
    for (std::uint32_t i = kBlock; i < size; ++i) out[i] = first + i;
  }

  // Static mode: weights cannot change before arrival, so a spike's whole row is scattered into
  // a ring of future arrival sums when it is emitted (one contiguous pass, no per-step search).
  void deliver_static(Step now) {
    const std::size_t slot = static_cast<std::size_t>(now) & ring_mask_;
    for (Index s : source_.spikes()) {
      scatter(s, now, matrix_.row_begin(s));
      count_arrivals(s, now);
    }
    events_ += std::exchange(arrival_count_[slot], 0u);
    flush_arrivals(ring_.data() + slot * matrix_.targets());
  }

  // Adds the synapses [from, row end) of a spike of `source` emitted at `emitted` to the ring.
  // ring_offset_[k] = delay * targets + target places synapse k relative to the emission slot;
  // rows are sorted by delay, so the synapses that wrap around the ring's end are the row's tail.
  void scatter(Index source, Step emitted, std::uint32_t from) {
    const std::size_t n = matrix_.targets(), slots = ring_mask_ + 1;
    const std::size_t slot = static_cast<std::size_t>(emitted) & ring_mask_;
    const std::uint32_t last = matrix_.row_end(source);
    const float* __restrict weight = matrix_.weights().data();
    float* __restrict ring = ring_.data();
    if (ring_offset_.empty()) {  // offsets beyond 32 bits: computed per synapse
      const Index* __restrict target = matrix_.target_ids().data();
      const std::uint16_t* __restrict delay = matrix_.delays().data();
      for (std::uint32_t k = from; k < last; ++k)
        ring[(static_cast<std::size_t>(emitted + delay[k]) & ring_mask_) * n + target[k]] += weight[k];
      return;
    }
    const Step first_wrapped = static_cast<Step>(slots - slot);
    const std::uint32_t wrap =
        first_wrapped > matrix_.max_delay_steps() ? last : std::max(from, matrix_.group_begin(source, first_wrapped));
    const std::uint32_t* __restrict offset = ring_offset_.data();
    const std::size_t here = slot * n;
    // Unrolled: as the learning loop, these are bound by their instruction count.
#pragma GCC unroll 4
    for (std::uint32_t k = from; k < wrap; ++k) ring[here + offset[k]] += weight[k];
    const std::size_t wrapped = here - slots * n;  // modulo 2^64: wrapped + offset = offset - (slots - slot) * n
#pragma GCC unroll 4
    for (std::uint32_t k = wrap; k < last; ++k) ring[wrapped + offset[k]] += weight[k];
  }

  // Events count on arrival, as in learning mode: the size of each delay group of a spike
  // emitted now goes to the slot of its arrival step (two contiguous passes around the wrap).
  void count_arrivals(Index source, Step now) {
    const std::size_t slot = static_cast<std::size_t>(now) & ring_mask_;
    const std::size_t groups = static_cast<std::size_t>(matrix_.max_delay_steps()) + 1;
    const std::size_t before_wrap = std::min(groups, ring_mask_ + 1 - slot);
    const std::uint32_t* __restrict offset = matrix_.group_offsets(source).data();
    std::uint32_t* __restrict arriving = arrival_count_.data();
    for (std::size_t d = 0; d < before_wrap; ++d) arriving[slot + d] += offset[d + 1] - offset[d];
    for (std::size_t d = before_wrap; d < groups; ++d) arriving[d - before_wrap] += offset[d + 1] - offset[d];
  }

  void flush_arrivals(float* __restrict arrivals) {
    float* __restrict port = port_;
    const std::size_t n = matrix_.targets();
    for (std::size_t j = 0; j < n; ++j) {
      port[j] += arrivals[j];
      arrivals[j] = 0.f;
    }
  }

  // Tells the rule the arrivals of every spike in flight up to step `through` it has not been told.
  // Rather than one call per delay group and step (for trace STDP a store into its table of every
  // group at every arrival, which crowds the first-level cache the delivery loop works in), each
  // spike's arrived groups are told as one run: at a target spike, when the spike leaves the
  // flight, at settle.
  void tell_arrivals(Step through) {
    for (std::size_t i = in_flight_head_; i < in_flight_.size(); ++i) tell(in_flight_[i], through);
  }
  void tell(InFlight& spike, Step through) {
    const Step last = std::min(through - spike.emitted, matrix_.max_delay_steps());
    if (last < spike.told) return;
    rule_.on_arrivals(static_cast<std::size_t>(spike.group_at_zero + spike.emitted + spike.told),
                      static_cast<std::size_t>(last - spike.told + 1), spike.emitted + spike.told);
    spike.told = last + 1;
  }

  // Learning mode: this step's spikes join those in flight, which drop out max_delay steps after
  // their emission (the list is compacted once its dropped head outweighs what is left).
  void admit_spikes(Step now) {
    const Step max_delay = matrix_.max_delay_steps();
    while (in_flight_head_ < in_flight_.size() && now - in_flight_[in_flight_head_].emitted > max_delay)
      tell(in_flight_[in_flight_head_++], now - 1);
    if (in_flight_head_ == in_flight_.size()) {
      in_flight_.clear();
      in_flight_head_ = 0;
    } else if (in_flight_head_ >= 1024 && 2 * in_flight_head_ >= in_flight_.size()) {
      in_flight_.erase(in_flight_.begin(), in_flight_.begin() + static_cast<std::ptrdiff_t>(in_flight_head_));
      in_flight_head_ = 0;
    }
    add_in_flight(source_.spikes(), now, now);
  }
  // Spikes emitted at `emitted` whose arrivals from step `from` on are delivered in learning mode.
  void add_in_flight(std::span<const Index> spikes, Step emitted, Step from) {
    const Step stride = matrix_.max_delay_steps() + 1;
    for (Index s : spikes) in_flight_.push_back({static_cast<Step>(s) * stride - emitted, emitted, from - emitted});
  }

  // Hands the pending arrivals from one delivery mode to the other at the start of step `now`.
  // Whole rows keep their spikes in flight in the same lists in both modes. Otherwise learning
  // mode receives the spikes of the last max_delay steps as in flight, and static mode the
  // synapses of those spikes that arrive from `now` on, oldest spike first.
  void switch_mode(Step now, bool to_static) {
    static_weights_mode_ = to_static;
    if (to_static) settle();  // static delivery reads weights the rule no longer changes
    if (whole_rows_) return;
    if (to_static) {
      if (ring_.empty()) allocate_ring();
      const Step reach = std::min(now - first_step_, matrix_.max_delay_steps());
      SpikeHistory::Cursor emitted(source_.history(), now - reach);
      const std::uint16_t* delay = matrix_.delays().data();
      for (Step age = reach; age >= 1; --age, emitted.forward())
        for (Index s : emitted.spikes()) {
          const std::uint32_t from = matrix_.group_begin(s, age);
          scatter(s, now - age, from);
          for (std::uint32_t k = from; k < matrix_.row_end(s); ++k)
            ++arrival_count_[static_cast<std::size_t>(now - age + delay[k]) & ring_mask_];
        }
      in_flight_.clear();
      in_flight_head_ = 0;
    } else {
      std::fill(ring_.begin(), ring_.end(), 0.f);
      std::fill(arrival_count_.begin(), arrival_count_.end(), 0);
      const Step reach = std::min(now - first_step_, matrix_.max_delay_steps());
      for (Step age = reach; age >= 1; --age) add_in_flight(source_.history().at(now - age), now - age, now);
    }
  }

  static std::size_t ring_slots(const SynapseMatrix& m) {
    return std::bit_ceil(static_cast<std::size_t>(m.max_delay_steps()) + 1);
  }

  // The one delay of each source's row when every row holds every target in order with one
  // delay, else empty.
  static std::vector<std::uint16_t> row_delays_of(const SynapseMatrix& m) {
    if (!m.dense_rows() || m.targets() == 0) return {};
    std::vector<std::uint16_t> delays(m.sources());
    for (Index s = 0; s < m.sources(); ++s) {
      const std::uint32_t first = m.row_begin(s);
      delays[s] = m.delay(first);
      for (std::uint32_t j = 0; j < m.targets(); ++j)
        if (m.delay(first + j) != delays[s]) return {};
    }
    return delays;
  }

  void allocate_ring() {
    const std::size_t n = matrix_.targets(), slots = ring_slots(matrix_);
    ring_.assign(slots * n, 0.f);
    arrival_count_.assign(slots, 0);
    if (!whole_rows_ && (static_cast<std::size_t>(matrix_.max_delay_steps()) + 1) * n <= UINT32_MAX) {
      ring_offset_.resize(matrix_.size());
      for (std::uint32_t k = 0; k < matrix_.size(); ++k)
        ring_offset_[k] = static_cast<std::uint32_t>(matrix_.delay(k) * n + matrix_.target(k));
    }
  }

  static std::size_t largest_group_of(const SynapseMatrix& m) {
    std::size_t largest = 0;
    for (std::size_t g = 0; g < m.groups(); ++g) largest = std::max<std::size_t>(largest, m.group_boundary(g + 1) - m.group_boundary(g));
    return largest;
  }

  // Whether batched learning can run: every source reaches every target once (column j lists
  // one synapse per source, in source order) and every (delay, target) offset fits 16 bits.
  static bool batchable(const SynapseMatrix& m) {
    const std::size_t n = m.targets(), sources = m.sources();
    if (m.size() != sources * n ||
        ((static_cast<std::size_t>(m.max_delay_steps()) + 1) << target_bits_of(m)) > UINT16_MAX + std::size_t{1})
      return false;
    for (Index j = 0; j < n; ++j) {
      const auto column = m.column(j);
      if (column.size() != sources) return false;
      for (Index s = 0; s < sources; ++s)
        if (m.source(column[s]) != s) return false;
    }
    return true;
  }
  // Bits of a target id: the sums of one step of a batch are a row of 2^bits, so that an offset
  // splits into its delay and target with a shift and a mask.
  static unsigned target_bits_of(const SynapseMatrix& m) {
    return m.targets() <= 1 ? 0u : static_cast<unsigned>(std::bit_width(m.targets() - 1));
  }
  void allocate_batches() {
    const std::size_t n = matrix_.targets();
    batch_offset_.resize(matrix_.size());
    for (std::uint32_t k = 0; k < matrix_.size(); ++k)
      batch_offset_[k] = static_cast<std::uint16_t>((std::size_t{matrix_.delay(k)} << target_bits_) | matrix_.target(k));
    batch_sums_.assign(static_cast<std::size_t>(kBatchSteps) << target_bits_, 0.f);
    column_delay_.resize(matrix_.size());
    for (Index j = 0; j < n; ++j) {
      const auto column = matrix_.column(j);
      for (Index s = 0; s < matrix_.sources(); ++s) column_delay_[j * matrix_.sources() + s] = matrix_.delay(column[s]);
    }
  }

  // Steps a batch: 32, 64, 128 and 256 measured with the increments as one table, 128 the fastest
  // on training presentations and blocks (half the ranges of 32; its sums are 256 KB for 400
  // targets, rows of 512).
  static constexpr Step kBatchSteps = 128;
  static constexpr std::uint32_t kBlock = 16;  // ids written per delay group before its size is looked at
  static constexpr std::size_t kPrefetch = 32;  // arrivals between a prefetch and its use
  static_assert(kBlock == 16, "write_consecutive spells out one block");

  SynapseMatrix matrix_;
  Rule rule_;
  bool static_weights_mode_ = false;
  std::vector<InFlight> in_flight_;
  Step learned_through_ = 0;  // the last step delivered in learning mode
  std::size_t in_flight_head_ = 0;
  std::size_t largest_group_ = largest_group_of(matrix_);
  std::vector<std::uint16_t> row_delay_ = row_delays_of(matrix_);  // per source; empty: rows are not whole
  bool whole_rows_ = !row_delay_.empty();
  std::size_t ring_mask_ = ring_slots(matrix_) - 1;
  // Whole rows, both modes: the sources whose spikes arrive at each ring slot's step.
  std::vector<std::vector<Index>> row_arrivals_ =
      std::vector<std::vector<Index>>(whole_rows_ ? ring_mask_ + 1 : 0);
  // The first step this projection delivered: spikes emitted before it existed never arrive.
  static constexpr Step kNotYet = INT64_MIN;
  Step first_step_ = kNotYet;
  AlignedVector<float> arrivals_ = AlignedVector<float>(matrix_.targets(), 0.f);
  std::vector<std::uint32_t> arriving_;  // synapses arriving this step (learning mode), with slack
  // Static mode, rows that are not whole:
  AlignedVector<float> ring_;                 // (power-of-two slots) x targets arrival sums
  std::vector<std::uint32_t> arrival_count_;  // synapses arriving per slot
  std::vector<std::uint32_t> ring_offset_;    // per synapse: delay x targets + target
  // Batched learning mode:
  unsigned target_bits_ = target_bits_of(matrix_);
  bool batchable_ = batches && batchable(matrix_);
  bool batched_learning_ = batchable_;
  std::vector<std::uint16_t> batch_offset_;  // per synapse: delay << target_bits_ | target
  AlignedVector<float> batch_sums_;          // per step of the batch (2^target_bits_ each) and target
  std::vector<std::uint16_t> column_delay_;  // per target and source: the delay (a target's column contiguous)
  TargetIncrements increments_{};
  Step batch_begin_ = 0, batch_end_ = kNotYet, batch_length_ = kBatchSteps;
  std::vector<BatchRange> ranges_;  // the batch's deliveries, in order
  AlignedVector<float> log_;        // per synapse of each range: the weight its arrival found
  std::size_t logged_ = 0;
  std::vector<Affected> affected_;  // scratch of post_in_batch
};

// The constructor and the three phase functions are defined outside the class, so that they are
// not inline: for the rules the library ships (StaticWeights here, TraceStdp in
// models/trace_stdp.hpp) the explicit instantiation declarations below keep a user's build from
// compiling them, and the library's compiled code runs, whatever the user's compiler flags.
// A user's own rule instantiates them from here.
template <PlasticityRule Rule>
MatrixProjection<Rule>::MatrixProjection(PopulationBase& source, PopulationBase& target, std::string_view port,
                                         SynapseMatrix matrix, Rule rule)
    : ProjectionBase(source, target, port), matrix_(std::move(matrix)), rule_(std::move(rule)) {
  if (matrix_.sources() != source.size() || matrix_.targets() != target.size())
    fail_parameter("projection {} -> {}: synapse matrix is {}x{}, expected {}x{} (source size x target size)",
                   source.name(), target.name(), matrix_.sources(), matrix_.targets(), source.size(), target.size());
}

template <PlasticityRule Rule>
void MatrixProjection<Rule>::deliver_pre(const StepContext& ctx) {
  if (first_step_ == kNotYet) {
    first_step_ = ctx.step;
    if constexpr (defers_to_rows)
      if (whole_rows_) rule_.defer_post_to_rows(matrix_);
  }
  const bool learn = plastic && ctx.learning;
  if (learn == static_weights_mode_) switch_mode(ctx.step, !learn);
  if (whole_rows_) {
    if (static_weights_mode_)
      deliver_static_rows(ctx.step);
    else
      deliver_learning_rows(ctx);
  } else if (static_weights_mode_) {
    deliver_static(ctx.step);
  } else if (batches_learning()) {
    deliver_learning_batched(ctx);
  } else {
    deliver_learning(ctx);
  }
}

template <PlasticityRule Rule>
void MatrixProjection<Rule>::deliver_post(const StepContext& ctx) {
  if constexpr (plastic) {
    if (!ctx.learning || target_.spikes().empty()) return;
    if (!whole_rows_) tell_arrivals(ctx.step);
    for (Index j : target_.spikes()) {
      if (batches_learning())
        post_in_batch(j, ctx.step);
      else
        rule_.on_post(matrix_, j, ctx.step);
    }
  }
}

template <PlasticityRule Rule>
void MatrixProjection<Rule>::settle() {
  if (!whole_rows_) tell_arrivals(learned_through_);  // none in flight in static mode
  if (batches_learning()) undo_beyond(learned_through_);
  if constexpr (defers_to_rows) rule_.settle(matrix_);
}

// Compiled into the library (core/src/matrix_projection.cpp).
extern template class MatrixProjection<StaticWeights>;

}  // namespace neuroshard
