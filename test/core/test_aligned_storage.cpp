// The arrays the step loops sweep as vectors start on a cache line: AlignedVector itself through
// growth, the shipped neuron models' state and a synapse matrix's weights. From the heap's usual
// 16-byte alignment most full-width vector accesses would straddle two lines.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "neuroshard/core/aligned_vector.hpp"
#include "neuroshard/core/synapse_matrix.hpp"
#include "neuroshard/models/all.hpp"

namespace {

using namespace neuroshard;

template <class T>
bool on_cache_line(const T* p) {
  return reinterpret_cast<std::uintptr_t>(p) % kCacheLine == 0;
}

TEST(AlignedStorage, StaysOnACacheLineAsItGrows) {
  AlignedVector<float> v;
  for (std::size_t n : {1u, 3u, 17u, 400u, 1000u, 100000u}) {
    v.resize(n, 1.f);
    EXPECT_TRUE(on_cache_line(v.data())) << "after resize to " << n;
  }
  AlignedVector<float> copy = v;
  EXPECT_TRUE(on_cache_line(copy.data()));
}

template <class M, class State>
void expect_state_aligned(const State& s) {
  if constexpr (requires { s.ge; }) {
    EXPECT_TRUE(on_cache_line(s.ge.data())) << M::name;
    EXPECT_TRUE(on_cache_line(s.gi.data())) << M::name;
  }
  EXPECT_TRUE(on_cache_line(s.v.data())) << M::name;
  EXPECT_TRUE(on_cache_line(s.refractory_left.data())) << M::name;
}

TEST(AlignedStorage, NeuronStateArraysStartOnCacheLines) {
  // Several small allocations first, so that the heap is not fresh.
  std::vector<std::vector<char>> clutter;
  for (int i = 1; i < 40; ++i) clutter.emplace_back(static_cast<std::size_t>(i * 7));
  Partition partition{{.dt_ms = 0.1}};
  auto& exc = partition.add_population<models::LifCondAdaptive>("exc", 401);
  auto& inh = partition.add_population<models::LifCond>("inh", 13);
  auto& cur = partition.add_population<models::LifCurr>("cur", 7);
  expect_state_aligned<models::LifCondAdaptive>(exc.state());
  EXPECT_TRUE(on_cache_line(exc.state().theta_scaled.data()));
  EXPECT_TRUE(on_cache_line(exc.state().since_spike.data()));
  expect_state_aligned<models::LifCond>(inh.state());
  expect_state_aligned<models::LifCurr>(cur.state());
  EXPECT_TRUE(on_cache_line(cur.state().i_syn.data()));
}

TEST(AlignedStorage, SynapseWeightsStartOnACacheLine) {
  std::vector<Synapse> synapses;
  for (Index s = 0; s < 5; ++s)
    for (Index t = 0; t < 3; ++t) synapses.push_back({s, t, 0.5f, static_cast<std::uint16_t>(s % 2)});
  SynapseMatrix m(5, 3, synapses);
  EXPECT_TRUE(on_cache_line(m.weights().data()));
}

}  // namespace
