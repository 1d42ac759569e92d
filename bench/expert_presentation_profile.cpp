// Instruction profile of one kind of presentation, for callgrind: the same expert and image as
// expert_presentation_bench, warmed up by three training presentations, then `count`
// presentations with learning on (train) or off (test). Only those presentations are collected:
//   valgrind --tool=callgrind --collect-atstart=no expert_presentation_profile train 3
// Instruction counts are stable where timings on a shared machine are not.
#include <cstdio>
#include <cstdlib>
#include <cstring>

#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#else
#define CALLGRIND_TOGGLE_COLLECT
#endif

#include "reference_expert_network.hpp"

int main(int argc, char** argv) {
  if (argc < 2 || (std::strcmp(argv[1], "train") != 0 && std::strcmp(argv[1], "test") != 0)) {
    std::fprintf(stderr, "usage: %s train|test [presentations = 3]\n", argv[0]);
    return 2;
  }
  const bool learning = std::strcmp(argv[1], "train") == 0;
  const int count = argc > 2 ? std::atoi(argv[2]) : 3;
  neuroshard::bench::ReferenceExpert expert;
  const auto rates = neuroshard::bench::nordland_rates();
  for (int warm = 0; warm < 3; ++warm) expert.present(rates, true);
  const auto events0 = expert.plastic.events();
  CALLGRIND_TOGGLE_COLLECT;
  for (int i = 0; i < count; ++i) expert.present(rates, learning);
  CALLGRIND_TOGGLE_COLLECT;
  std::printf("%s: %d presentations, %.0f input events each\n", argv[1], count,
              double(expert.plastic.events() - events0) / count);
}
