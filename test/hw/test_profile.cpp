// Resource profiles: the shipped ones load with the published figures; malformed documents are
// rejected with an error naming the field.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "neuroshard/hw/resource_profile.hpp"

using namespace neuroshard::hw;
using nlohmann::json;

namespace {

json loihi1_document() { return builtin_profile("loihi1").to_json(); }

// The message of the ProfileError raised by parsing `document`.
std::string error_of(const json& document) {
  try {
    parse_profile(document, "test.json");
  } catch (const ProfileError& e) {
    return e.what();
  }
  return "no error";
}

void expect_error(const json& document, const std::string& expected_part) {
  const std::string message = error_of(document);
  EXPECT_NE(message.find(expected_part), std::string::npos) << message;
  EXPECT_NE(message.find("test.json"), std::string::npos) << message;
}

}  // namespace

TEST(ResourceProfile, Loihi1HasThePublishedFigures) {
  const ResourceProfile p = builtin_profile("loihi1");
  EXPECT_EQ(p.name, "loihi1");
  EXPECT_EQ(p.core.compartments, 1024);
  EXPECT_EQ(p.core.input_axons, 4096);
  EXPECT_EQ(p.core.output_axons, 4096);
  EXPECT_EQ(p.core.synapse_memory_bits, 1048576);
  EXPECT_EQ(p.core.threshold_configurations, 8);
  EXPECT_EQ(p.synapses.block_max_synapses, 64);
  EXPECT_EQ(p.synapses.block_header_bits, 10);
  EXPECT_EQ(p.chip.cores_per_chip, 128);
  EXPECT_DOUBLE_EQ(p.costs.synaptic_op.energy_pj, 23.6);
  EXPECT_DOUBLE_EQ(p.costs.neuron_update_inactive.time_ns, 5.3);
  EXPECT_FALSE(p.neurons.programmable_neurons);
  // Barrier: 113 ns for one tile, 465 ns for 32, linear between.
  EXPECT_DOUBLE_EQ(p.barrier_ns(1), 113.0);
  EXPECT_DOUBLE_EQ(p.barrier_ns(32), 465.0);
  EXPECT_NEAR(p.barrier_ns(2), 113.0 + 352.0 / 31.0, 1e-9);
}

TEST(ResourceProfile, Loihi2HasProgrammableNeurons) {
  const ResourceProfile p = builtin_profile("loihi2");
  EXPECT_EQ(p.core.compartments, 8192);
  EXPECT_EQ(p.core.threshold_configurations, 0);
  EXPECT_TRUE(p.neurons.programmable_neurons);
}

TEST(ResourceProfile, RoundTripsThroughJson) {
  const ResourceProfile p = builtin_profile("loihi1");
  const ResourceProfile q = parse_profile(p.to_json(), "round trip");
  EXPECT_EQ(q.to_json(), p.to_json());
}

TEST(ResourceProfile, ErrorsNameTheField) {
  json d = loihi1_document();
  d["core"]["compartments"] = -3;
  expect_error(d, "field 'core.compartments' must be an integer in 1 ..");

  d = loihi1_document();
  d["core"].erase("synapse_memory_bits");
  expect_error(d, "missing field 'core.synapse_memory_bits'");

  d = loihi1_document();
  d["costs"]["hop_east_west"]["energy_pj"] = "three";
  expect_error(d, "field 'costs.hop_east_west.energy_pj' must be a number");

  d = loihi1_document();
  d["neurons"]["programmable_neurons"] = 1;
  expect_error(d, "field 'neurons.programmable_neurons' must be true or false");

  d = loihi1_document();
  d["synapse_encoding"]["block_max_synapse"] = 64;  // misspelt
  expect_error(d, "unknown field 'synapse_encoding.block_max_synapse'");

  d = loihi1_document();
  d["chip"]["cores_per_tile"] = 3;
  expect_error(d, "field 'chip.cores_per_chip' = 128 must equal cores_per_tile x tiles_x x tiles_y");

  d = loihi1_document();
  d["synapse_encoding"]["max_weight_bits"] = 9;  // the quantiser's mantissas are 8 bits
  expect_error(d, "field 'synapse_encoding.max_weight_bits' must be an integer in 1 .. 8, got 9");

  d = loihi1_document();
  d["sources"] = {"a", 2};
  expect_error(d, "field 'sources[1]' must be a string");

  expect_error(json::array(), "the document must be an object");
}

TEST(ResourceProfile, MissingFilesAndNamesAreReported) {
  EXPECT_THROW(load_profile("/nonexistent/profile.json"), ProfileError);
  try {
    builtin_profile("truenorth");
    FAIL();
  } catch (const ProfileError& e) {
    EXPECT_NE(std::string(e.what()).find("truenorth"), std::string::npos);
  }
}
