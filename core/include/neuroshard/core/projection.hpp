#pragma once
#include <cstdint>
#include <string>

#include "neuroshard/core/population.hpp"
#include "neuroshard/core/step_context.hpp"

namespace neuroshard {

// A set of synapses from one population into one input port of another. The partition calls
// deliver_pre once per step after thresholds (the pre-synaptic pathway, arrivals of this step)
// and deliver_post after every projection's pre-synaptic pathway (plasticity driven by the
// target's spikes).
class ProjectionBase {
 public:
  ProjectionBase(PopulationBase& source, PopulationBase& target, std::string_view port)
      : source_(source), target_(target), port_name_(port), port_(target.input(port)) {}
  ProjectionBase(const ProjectionBase&) = delete;
  ProjectionBase& operator=(const ProjectionBase&) = delete;
  virtual ~ProjectionBase() = default;

  PopulationBase& source() const { return source_; }
  PopulationBase& target() const { return target_; }
  const std::string& port() const { return port_name_; }

  virtual Step max_delay_steps() const = 0;
  virtual std::size_t synapse_count() const = 0;
  virtual void deliver_pre(const StepContext& ctx) = 0;
  virtual void deliver_post(const StepContext&) {}
  // Whether the projection adds to its targets at steps when no spike arrives (a rate-based
  // drive): a partition holding one is never quiet.
  virtual bool drives_without_spikes() const { return false; }
  // Brings state whose updates were deferred up to date (weights of a rule that defers its
  // post-synaptic updates); the partition calls it at the end of every run.
  virtual void settle() {}

  // Synaptic events delivered so far: one pre-synaptic spike reaching one target neuron. Exact
  // between runs; inside one, batched learning counts a batch's arrivals when it delivers them.
  std::uint64_t events() const { return events_; }

 protected:
  PopulationBase& source_;
  PopulationBase& target_;
  std::string port_name_;
  float* port_;
  std::uint64_t events_ = 0;
};

}  // namespace neuroshard
