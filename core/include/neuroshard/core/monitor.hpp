#pragma once
// Monitors observe a population after every step. They never change the simulation.
#include <algorithm>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "neuroshard/core/population.hpp"
#include "neuroshard/core/step_context.hpp"

namespace neuroshard {

class Monitor {
 public:
  virtual ~Monitor() = default;
  virtual void record(const StepContext& ctx) = 0;
  // Whether the monitor needs every step recorded even when nothing fires (a state trace): a
  // partition holding one never relaxes a stretch in closed form.
  virtual bool samples_every_step() const { return false; }
};

// Spike count per neuron since the last restart() (a counting window), leaving out the steps run
// while paused. restart() before an image and pause() after it count the image's spikes alone,
// not those of the rest that follows it (the reference counts both: restart() only).
class SpikeCountMonitor final : public Monitor {
 public:
  explicit SpikeCountMonitor(const PopulationBase& population) : population_(population), counts_(population.size()) {}
  void record(const StepContext&) override {
    if (!counting_) return;
    for (Index i : population_.spikes()) ++counts_[i];
  }
  // Zeroes the counts and counts from the next step on (paused or not before).
  void restart() {
    std::fill(counts_.begin(), counts_.end(), 0u);
    counting_ = true;
  }
  // Stops counting, keeping the counts, until resume() or restart().
  void pause() { counting_ = false; }
  void resume() { counting_ = true; }
  bool counting() const { return counting_; }
  std::span<const std::uint32_t> counts() const { return counts_; }
  std::uint64_t total() const {
    std::uint64_t sum = 0;
    for (auto c : counts_) sum += c;
    return sum;
  }

 private:
  const PopulationBase& population_;
  std::vector<std::uint32_t> counts_;
  bool counting_ = true;
};

// The step of each neuron's first spike since the last restart(from), counted from `from`
// (time-to-first-spike: a stronger drive crosses threshold sooner), or kNoSpike.
class FirstSpikeMonitor final : public Monitor {
 public:
  static constexpr Step kNoSpike = -1;
  explicit FirstSpikeMonitor(const PopulationBase& population)
      : population_(population), first_(population.size(), kNoSpike) {}
  void record(const StepContext& ctx) override {
    for (Index i : population_.spikes())
      if (first_[i] == kNoSpike) first_[i] = ctx.step - from_;
  }
  void restart(Step from) {
    from_ = from;
    std::fill(first_.begin(), first_.end(), kNoSpike);
  }
  std::span<const Step> first_spikes() const { return first_; }

 private:
  const PopulationBase& population_;
  Step from_ = 0;
  std::vector<Step> first_;
};

struct SpikeEvent {
  Step step;
  Index neuron;
  friend bool operator==(const SpikeEvent&, const SpikeEvent&) = default;
};

// Every spike of a population, in step order (neurons in firing order within a step).
class SpikeRasterMonitor final : public Monitor {
 public:
  explicit SpikeRasterMonitor(const PopulationBase& population) : population_(population) {}
  void record(const StepContext& ctx) override {
    for (Index i : population_.spikes()) events_.push_back({ctx.step, i});
  }
  const std::vector<SpikeEvent>& events() const { return events_; }
  void clear() { events_.clear(); }

 private:
  const PopulationBase& population_;
  std::vector<SpikeEvent> events_;
};

// The value of one variable of chosen neurons at the end of every step: row-major
// (steps x neurons).
class StateTraceMonitor final : public Monitor {
 public:
  StateTraceMonitor(const PopulationBase& population, std::string_view variable, std::vector<Index> neurons);
  void record(const StepContext&) override {
    for (Index i : neurons_) samples_.push_back(population_.read(variable_, i));
  }
  bool samples_every_step() const override { return true; }
  std::size_t steps_recorded() const { return neurons_.empty() ? 0 : samples_.size() / neurons_.size(); }
  // Value of the n-th recorded neuron after the s-th recorded step.
  double at(std::size_t step, std::size_t n) const { return samples_[step * neurons_.size() + n]; }
  const std::vector<Index>& neurons() const { return neurons_; }

 private:
  const PopulationBase& population_;
  std::size_t variable_;
  std::vector<Index> neurons_;
  std::vector<double> samples_;
};

}  // namespace neuroshard
