// The integer compartment and integer dense synapses against Lava's bit-accurate Loihi model:
// every case of test/fixtures/lava_bitacc/vectors.json (computed by Lava's PyLifModelBitAcc,
// PyLifResetModelBitAcc and PyDenseModelBitAcc; see the fixture's README) runs in a Partition,
// and u, v and the spikes must equal Lava's at every step, for every neuron.
//
// Inputs as Lava drives them:
//   dense   a SpikeListSource fires spikes[j][t] at step t into a FixedDense of the case's raw
//           weights as the synapse memory stores them (stored_weights, checked against Lava's
//           effective_weights); a spike of step t reaches the compartment at t + 1, as in Lava.
//   direct  a_in[i][t] enters neuron i's accumulator before step t, as the activation of one
//           exponent-0 synapse group (synaptic_input).
//   none    no input.
// Two cases carry the tag lava_quirk (behaviour a 24-bit register need not share); the test says
// below how each is answered.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "neuroshard/core/partition.hpp"
#include "neuroshard/hw/fixed_arithmetic.hpp"
#include "neuroshard/hw/fixed_compartment.hpp"
#include "neuroshard/hw/fixed_synapses.hpp"
#include "neuroshard/models/spike_list_source.hpp"

using namespace neuroshard;
using nlohmann::json;
namespace fx = neuroshard::hw::fixed;

namespace {

const json& vectors() {
  static const json document = [] {
    const std::string path = std::string(NEUROSHARD_FIXTURES) + "/lava_bitacc/vectors.json";
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot open " + path);
    return json::parse(in);
  }();
  return document;
}

std::vector<std::string> case_names() {
  std::vector<std::string> names;
  for (const auto& c : vectors().at("cases")) names.push_back(c.at("name"));
  return names;
}

const json& case_named(const std::string& name) {
  for (const auto& c : vectors().at("cases"))
    if (c.at("name") == name) return c;
  throw std::runtime_error("no case " + name);
}

bool tagged(const json& c, const std::string& tag) {
  for (const auto& t : c.at("tags"))
    if (t == tag) return true;
  return false;
}

// A matrix given as Lava holds Dense weights, (targets x sources), as (sources x targets).
hw::IntMatrix sources_by_targets(const json& rows) {
  const auto targets = static_cast<Eigen::Index>(rows.size()), sources = static_cast<Eigen::Index>(rows.at(0).size());
  hw::IntMatrix m(sources, targets);
  for (Eigen::Index i = 0; i < targets; ++i)
    for (Eigen::Index j = 0; j < sources; ++j) m(j, i) = rows.at(i).at(j).get<std::int32_t>();
  return m;
}

struct Recorded {
  std::vector<std::vector<std::int64_t>> u, v, s;  // [step][neuron]
};

// Runs one case through the project's compartment and synapses.
Recorded run_case(const json& c) {
  const json& neuron = c.at("neuron");
  const json& input = c.at("input");
  const auto n = neuron.at("n").get<std::size_t>();
  const auto steps = c.at("steps").get<Step>();

  hw::FixedCompartment::Parameters p;
  p.du = neuron.at("du");
  p.dv = neuron.at("dv");
  p.threshold_mantissas = {neuron.at("vth").get<std::int32_t>()};
  p.bias_mantissas = neuron.at("bias_mant").get<std::vector<std::int32_t>>();
  p.bias_exponents = neuron.at("bias_exp").get<std::vector<int>>();
  if (c.at("process") == "LIFReset") {
    // Lava resets at 1-based time_step with time_step % interval == offset % interval, i.e. at
    // 0-based step t with t % interval == (offset - 1) mod interval.
    const auto interval = neuron.at("reset_interval").get<std::int32_t>();
    const auto offset = neuron.at("reset_offset").get<std::int32_t>();
    p.reset_interval = interval;
    p.reset_phase = ((offset % interval) - 1 + interval) % interval;
  }

  Partition partition({.dt_ms = 1.0});
  auto& cx = partition.add_population<hw::FixedCompartment>("lif", n, p);
  const auto u0 = neuron.at("u0").get<std::vector<std::int32_t>>();
  const auto v0 = neuron.at("v0").get<std::vector<std::int32_t>>();
  for (std::size_t i = 0; i < n; ++i) {
    cx.state().u[i] = u0[i];
    cx.state().v[i] = v0[i];
  }

  const std::string kind = input.at("kind");
  if (kind == "dense") {
    std::vector<models::SpikeListSource::Spike> spikes;
    const json& trains = input.at("spikes");
    for (std::size_t j = 0; j < trains.size(); ++j)
      for (std::size_t t = 0; t < trains[j].size(); ++t)
        if (trains[j][t].get<int>() != 0) spikes.push_back({double(t), static_cast<Index>(j)});
    auto& source = partition.add_population<models::SpikeListSource>("ring_buffer", trains.size(), {spikes});
    const int weight_bits = input.at("num_weight_bits");
    const hw::IntMatrix stored = hw::stored_weights(sources_by_targets(input.at("weights")), weight_bits);
    EXPECT_EQ(stored, sources_by_targets(input.at("effective_weights"))) << "stored weights differ from Lava's";
    partition.connect(source, cx, "a_in", hw::FixedDense{stored, {}, input.at("weight_exp").get<int>(), 0, weight_bits});
  } else if (kind != "direct" && kind != "none") {
    ADD_FAILURE() << "unknown input kind " << kind;
  }

  std::vector<Index> all(n);
  for (std::size_t i = 0; i < n; ++i) all[i] = static_cast<Index>(i);
  auto& u = partition.monitor_state(cx, "u", all);
  auto& v = partition.monitor_state(cx, "v", all);
  auto& raster = partition.monitor_spikes(cx);
  for (Step t = 0; t < steps; ++t) {
    if (kind == "direct") {
      std::int32_t* accumulator = hw::FixedCompartment::integer_port(cx.state());
      for (std::size_t i = 0; i < n; ++i)
        accumulator[i] += fx::synaptic_input(input.at("a_in").at(i).at(static_cast<std::size_t>(t)).get<std::int32_t>(), 0);
    }
    partition.step();
  }

  Recorded r;
  r.s.assign(static_cast<std::size_t>(steps), std::vector<std::int64_t>(n, 0));
  for (Step t = 0; t < steps; ++t) {
    std::vector<std::int64_t> ut(n), vt(n);
    for (std::size_t i = 0; i < n; ++i) {
      ut[i] = static_cast<std::int64_t>(u.at(static_cast<std::size_t>(t), i));
      vt[i] = static_cast<std::int64_t>(v.at(static_cast<std::size_t>(t), i));
    }
    r.u.push_back(ut);
    r.v.push_back(vt);
  }
  for (const auto& e : raster.events()) r.s[static_cast<std::size_t>(e.step)][e.neuron] = 1;
  return r;
}

std::vector<std::vector<std::int64_t>> lava(const json& c, const char* what) {
  return c.at("record").at(what).get<std::vector<std::vector<std::int64_t>>>();
}

// Compares step by step and names the first step and neuron that differ.
void expect_same(const std::vector<std::vector<std::int64_t>>& ours, const std::vector<std::vector<std::int64_t>>& theirs,
                 const char* what) {
  ASSERT_EQ(ours.size(), theirs.size()) << what << ": steps";
  for (std::size_t t = 0; t < ours.size(); ++t)
    for (std::size_t i = 0; i < ours[t].size(); ++i)
      if (ours[t][i] != theirs[t].at(i)) {
        ADD_FAILURE() << what << " differs first at step " << t << ", neuron " << i << ": ours " << ours[t][i]
                      << ", Lava's " << theirs[t][i];
        return;
      }
}

class LavaBitAccuracy : public testing::TestWithParam<std::string> {};

TEST_P(LavaBitAccuracy, SameUVAndSpikesAtEveryStep) {
  const json& c = case_named(GetParam());
  const Recorded ours = run_case(c);
  auto u = lava(c, "u"), v = lava(c, "v"), s = lava(c, "s");
  if (GetParam() == "quirk_u_at_plus_minus_2p23") {
    // Lava wraps u once with `u > 2^23` and `u <= -2^23`, so it keeps exactly +2^23 (outside the
    // 24-bit range) and turns -2^23 into +2^23. A 24-bit two's-complement register holds -2^23 in
    // both places (docs/hardware.md, "Checked against Lava"); that is the answer here. The u values
    // of the case, hand-computed with du = 0 (factor 4095/4096) and a_in = +-32767 (+-2097088):
    //   +6293057 -> 6291520 + 2097088 = +2^23   Lava +2^23, ours -2^23
    //   -6293057 -> -6291520 - 2097088 = -2^23  Lava +2^23, ours -2^23
    //   +6293058 -> 6291521 + 2097088 = 2^23 + 1 -> both -2^23 + 1
    //   -6293058 -> -6291521 - 2097088 = -2^23 - 1 -> both 2^23 - 1
    // v (dv = 4095 keeps 1/4096 of v) then follows u, and neurons 0 and 1 do not fire at step 0.
    ASSERT_EQ(u[0][0], 1 << 23);
    ASSERT_EQ(u[0][1], 1 << 23);
    EXPECT_EQ(ours.u[0][0], -(1 << 23));
    EXPECT_EQ(ours.u[0][1], -(1 << 23));
    EXPECT_EQ(ours.s[0][0], 0);
    EXPECT_EQ(ours.s[0][1], 0);
    for (std::size_t t = 0; t < u.size(); ++t)
      for (std::size_t i = 0; i < 2; ++i) {
        u[t][i] = ours.u[t][i];  // neurons 0 and 1 follow the other wrap; neurons 2 and 3 must match
        v[t][i] = ours.v[t][i];
        s[t][i] = ours.s[t][i];
      }
  }
  // quirk_a_in_beyond_16_bits needs no exception: the accumulator keeps the whole sum, as Lava does.
  expect_same(ours.u, u, "u");
  expect_same(ours.v, v, "v");
  expect_same(ours.s, s, "spikes");
}

INSTANTIATE_TEST_SUITE_P(Vectors, LavaBitAccuracy, testing::ValuesIn(case_names()),
                         [](const testing::TestParamInfo<std::string>& info) { return info.param; });

TEST(LavaBitAccuracy, FixtureHoldsEveryCase) {
  EXPECT_EQ(vectors().at("generator").at("lava_commit"), "b6822fbc0e85730fc0da6979451f42fef038fb71");
  EXPECT_EQ(vectors().at("cases").size(), 33u);
  std::size_t quirks = 0;
  for (const auto& c : vectors().at("cases")) quirks += tagged(c, "lava_quirk") ? 1 : 0;
  EXPECT_EQ(quirks, 2u);
}

}  // namespace
