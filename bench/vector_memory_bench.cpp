// What indexed loads and stores cost on this CPU, per element: the scalar read-modify-write the
// delivery loops use, against AVX2 / AVX-512 gathers and scatters over the same indices into a
// table the size of a target population (in the first-level cache). It decides whether a vector
// form of per-synapse delivery can pay: a delay group holds ~4 synapses, so a vector of 8 lanes
// carries ~4 useful elements.
// BM_RowDelivery times the static delivery loop alone, for where its sums lie.
//   bench/vector_memory_bench   (counters ns_per_element, ns_per_arrival)
#include <benchmark/benchmark.h>
#include <immintrin.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

namespace {

constexpr std::size_t kTable = 416;       // 400 targets, padded
constexpr std::size_t kIndices = 1 << 16;

// Random indices; within each aligned block of 16 all distinct, as the targets of one group are.
std::vector<std::int32_t> indices() {
  std::mt19937 rng(1);
  std::vector<std::int32_t> idx(kIndices);
  for (std::size_t i = 0; i < kIndices; ++i) idx[i] = static_cast<std::int32_t>((i % 16) * 26 + rng() % 26);
  return idx;
}

// Times `pass(table, indices)`, one pass over all indices, and reports the cost per index.
template <class Pass>
void time_passes(benchmark::State& state, Pass pass) {
  std::vector<float> table(kTable, 1.f);
  const auto idx = indices();
  for (auto _ : state) {
    pass(table.data(), idx.data());
    benchmark::DoNotOptimize(table.data());
    benchmark::ClobberMemory();
  }
  const double elements = static_cast<double>(state.iterations()) * kIndices;
  state.counters["ns_per_element"] =
      benchmark::Counter(elements * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_ScalarReadModifyWrite(benchmark::State& state) {
  time_passes(state, [](float* table, const std::int32_t* idx) {
    for (std::size_t i = 0; i < kIndices; ++i) table[idx[i]] += 1.f;
  });
}
BENCHMARK(BM_ScalarReadModifyWrite);

#if defined(__AVX2__)
void BM_Gather8(benchmark::State& state) {
  time_passes(state, [](float* table, const std::int32_t* idx) {
    __m256 sum = _mm256_setzero_ps();
    for (std::size_t i = 0; i < kIndices; i += 8)
      sum = _mm256_add_ps(sum, _mm256_i32gather_ps(table, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(idx + i)), 4));
    benchmark::DoNotOptimize(sum);
  });
}
BENCHMARK(BM_Gather8);
#endif

#if defined(__AVX512F__) && defined(__AVX512VL__)
// All lanes, from a zeroed source (the unmasked intrinsic's undefined source draws a GCC warning).
__m512 gather16(const float* table, __m512i at) {
  return _mm512_mask_i32gather_ps(_mm512_setzero_ps(), static_cast<__mmask16>(0xFFFF), at, table, 4);
}

void BM_Gather16(benchmark::State& state) {
  time_passes(state, [](float* table, const std::int32_t* idx) {
    __m512 sum = _mm512_setzero_ps();
    for (std::size_t i = 0; i < kIndices; i += 16) sum = _mm512_add_ps(sum, gather16(table, _mm512_loadu_si512(idx + i)));
    benchmark::DoNotOptimize(sum);
  });
}
BENCHMARK(BM_Gather16);

void BM_Scatter8(benchmark::State& state) {
  time_passes(state, [](float* table, const std::int32_t* idx) {
    for (std::size_t i = 0; i < kIndices; i += 8)
      _mm256_i32scatter_ps(table, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(idx + i)), _mm256_set1_ps(1.f), 4);
  });
}
BENCHMARK(BM_Scatter8);

// The vector form of the sums' update: gather, add, scatter back (conflict-free lanes).
void BM_GatherAddScatter16(benchmark::State& state) {
  time_passes(state, [](float* table, const std::int32_t* idx) {
    for (std::size_t i = 0; i < kIndices; i += 16) {
      const __m512i at = _mm512_loadu_si512(idx + i);
      _mm512_i32scatter_ps(table, at, _mm512_add_ps(gather16(table, at), _mm512_set1_ps(1.f)), 4);
    }
  });
}
BENCHMARK(BM_GatherAddScatter16);
#endif

// The static delivery of the reference expert's input rows, alone: 784 rows of 400 synapses, each
// row's targets in random order with delays 0..100 steps and sorted by delay, a weight and a
// 32-bit offset per synapse (delay x 400 + target), `sums[offset] += weight` for a stream of
// random rows. Where the sums lie: 0, a ring of 101 steps (160 KB, the second-level cache); 1,
// the offsets folded into one step's 400 sums (1.6 KB, the first-level cache); 2, the row's k-th
// synapse at sums[4 k] (increasing addresses). The same instructions in all three.
void BM_RowDelivery(benchmark::State& state) {
  constexpr std::size_t kRows = 784, kTargets = 400, kSteps = 101, kSpikes = 4096;
  const auto where = state.range(0);
  std::mt19937 rng(1);
  std::vector<std::uint32_t> offset(kRows * kTargets);
  for (std::size_t r = 0; r < kRows; ++r) {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> synapses(kTargets);  // (delay, target)
    for (std::uint32_t j = 0; j < kTargets; ++j) synapses[j] = {static_cast<std::uint32_t>(rng() % kSteps), j};
    std::sort(synapses.begin(), synapses.end());
    for (std::size_t j = 0; j < kTargets; ++j) {
      const auto [delay, target] = synapses[j];
      offset[r * kTargets + j] = where == 1   ? target
                                 : where == 2 ? static_cast<std::uint32_t>(4 * j)
                                              : delay * kTargets + target;
    }
  }
  const std::vector<float> weight(kRows * kTargets, 1e-3f);
  std::vector<float> sums(kSteps * kTargets * 4, 0.f);
  std::vector<std::uint32_t> spikes(kSpikes);
  for (auto& s : spikes) s = static_cast<std::uint32_t>(rng() % kRows);
  for (auto _ : state) {
    for (std::uint32_t s : spikes) {
      const std::uint32_t* __restrict at = offset.data() + s * kTargets;
      const float* __restrict w = weight.data() + s * kTargets;
      float* __restrict into = sums.data();
#pragma GCC unroll 4
      for (std::size_t k = 0; k < kTargets; ++k) into[at[k]] += w[k];
    }
    benchmark::DoNotOptimize(sums.data());
    benchmark::ClobberMemory();
  }
  state.counters["ns_per_arrival"] = benchmark::Counter(static_cast<double>(kSpikes * kTargets) * 1e-9,
                                                        benchmark::Counter::kIsIterationInvariantRate |
                                                            benchmark::Counter::kInvert);
}
BENCHMARK(BM_RowDelivery)->ArgName("sums")->Arg(0)->Arg(1)->Arg(2);

}  // namespace

BENCHMARK_MAIN();
