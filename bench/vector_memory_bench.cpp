// What indexed loads and stores cost on this CPU, per element: the scalar read-modify-write the
// delivery loops use, against AVX2 / AVX-512 gathers and scatters over the same indices into a
// table the size of a target population (in the first-level cache). It decides whether a vector
// form of per-synapse delivery can pay: a delay group holds ~4 synapses, so a vector of 8 lanes
// carries ~4 useful elements.
//   bench/vector_memory_bench   (counter ns_per_element)
#include <benchmark/benchmark.h>
#include <immintrin.h>

#include <cstdint>
#include <random>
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

}  // namespace

BENCHMARK_MAIN();
