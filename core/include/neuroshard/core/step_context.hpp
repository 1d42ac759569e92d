#pragma once
#include "neuroshard/core/random.hpp"
#include "neuroshard/core/time.hpp"

namespace neuroshard {

// What a model sees of the partition while it advances one step.
struct StepContext {
  Step step = 0;           // the step being computed
  double dt_ms = 0.1;
  bool learning = false;   // plasticity and adaptation are on
  RandomStream* rng = nullptr;
};

}  // namespace neuroshard
