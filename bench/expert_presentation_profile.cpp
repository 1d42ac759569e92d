// Instruction profile of one kind of presentation, for callgrind: the same expert and images as
// expert_presentation_bench, warmed up by three training presentations, then `count`
// presentations with learning on (train, or block: the 25 images of a training block in turn)
// or off (test), with the reference's per-synapse input delays or (block-per-source, ...) one
// delay per input, on the reference's 0.1 ms step or another. Only those presentations are collected:
//   valgrind --tool=callgrind --collect-atstart=no expert_presentation_profile train 3
// Instruction counts are stable where timings on a shared machine are not.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#else
#define CALLGRIND_TOGGLE_COLLECT
#endif

#include "reference_expert_network.hpp"

int main(int argc, char** argv) {
  std::string mode = argc > 1 ? argv[1] : "";
  // The -per-source forms: one input delay per input, delivered as whole rows.
  // The -relaxed forms: the rests in closed form once quiet (Partition::run_relaxed).
  const bool relaxed = mode.ends_with("-relaxed");
  if (relaxed) mode.resize(mode.size() - std::string("-relaxed").size());
  const bool per_source = mode.ends_with("-per-source");
  if (per_source) mode.resize(mode.size() - std::string("-per-source").size());
  if (mode != "train" && mode != "test" && mode != "block") {
    std::fprintf(stderr, "usage: %s train|test|block[-per-source][-relaxed] [presentations = 3] [dt_ms = 0.1]\n",
                 argv[0]);
    return 2;
  }
  const int count = argc > 2 ? std::atoi(argv[2]) : 3;
  const double dt_ms = argc > 3 ? std::atof(argv[3]) : 0.1;
  neuroshard::bench::ReferenceExpert expert(
      {.per_source_delays = per_source, .dt_ms = dt_ms, .closed_form_rest = relaxed});
  // block: training on the 25 images of one block in turn; train / test: one image again and again.
  const auto images = mode == "block" ? neuroshard::bench::block_rates()
                                      : std::vector<std::vector<float>>{neuroshard::bench::nordland_rates()};
  for (int warm = 0; warm < 3; ++warm) expert.present(images[0], true);
  const auto events0 = expert.plastic.events();
  CALLGRIND_TOGGLE_COLLECT;
  for (int i = 0; i < count; ++i) expert.present(images[static_cast<std::size_t>(i) % images.size()], mode != "test");
  CALLGRIND_TOGGLE_COLLECT;
  std::printf("%s: %d presentations, %.0f input events each\n", mode.c_str(), count,
              double(expert.plastic.events() - events0) / count);
  if (relaxed) std::printf("%.0f of each rest's steps advanced in closed form\n", expert.rest_steps_relaxed());
}
