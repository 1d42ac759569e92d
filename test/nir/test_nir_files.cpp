// Reading and writing NIR graph files (nir/graph.hpp).
#include <gtest/gtest.h>

#include "../support/error_message.hpp"
#include "../support/scratch_folder.hpp"
#include "neuroshard/nir/graph.hpp"
#include "peers.hpp"

namespace neuroshard::nir {
namespace {

using test_support::message_of;
using test_support::nir_peers;

TEST(NirFiles, ReadsTheReferenceGraphAsNirWritesIt) {
  NEUROSHARD_REQUIRE_NIR_PEERS();
  const Graph g = read_graph(nir_peers() / "reference_graph.nir");
  ASSERT_EQ(g.nodes.size(), 7u);
  EXPECT_EQ(g.nodes.front().name, "cubalif");  // sorted by name, as h5py lists them
  EXPECT_EQ(g.node("cubalif").type, "CubaLIF");
  EXPECT_EQ(g.node("lin_in").at("weight").shape, (std::vector<std::size_t>{2, 3}));
  EXPECT_EQ(g.node("input").at("shape").values, std::vector<double>{3});
  EXPECT_TRUE(g.node("input").at("shape").integer);
  EXPECT_EQ(g.node("delay").at("delay").values.size(), 2u);
  ASSERT_EQ(g.edges.size(), 7u);
  bool recurrent = false;
  for (const auto& e : g.edges) recurrent |= e.source == "lin_rec" && e.target == "cubalif";
  EXPECT_TRUE(recurrent);
}

TEST(NirFiles, ReadsFloat64AndOldSamples) {
  NEUROSHARD_REQUIRE_NIR_PEERS();
  // two_lif_neurons.nir is float64 and uncompressed (NIR 0.2), lif_norse.nir NIR 0.1.1.
  const Graph two = read_graph(nir_peers() / "samples" / "two_lif_neurons.nir");
  EXPECT_EQ(two.node("lif1").type, "LIF");
  EXPECT_GT(two.node("lif1").at("v_leak").values.at(0), two.node("lif1").at("v_threshold").values.at(0));
  EXPECT_EQ(read_graph(nir_peers() / "samples" / "lif_norse.nir").node("0").type, "Affine");
}

TEST(NirFiles, ReadsNodesItCannotRun) {
  NEUROSHARD_REQUIRE_NIR_PEERS();
  const Graph g = read_graph(nir_peers() / "samples" / "cnn_sinabs.nir");
  EXPECT_EQ(g.node("0").type, "Conv2d");
  EXPECT_EQ(g.node("0").at("weight").shape.size(), 4u);
}

TEST(NirFiles, RefusesTheInvalidSampleNamingTheEdge) {
  NEUROSHARD_REQUIRE_NIR_PEERS();
  const std::string m = message_of<NirError>(
      [] { read_graph(nir_peers() / "samples" / "INVALID_braille_noDelay_bias_zero_subgraph.nir"); });
  EXPECT_NE(m.find("INVALID_braille_noDelay_bias_zero_subgraph.nir"), std::string::npos) << m;
  EXPECT_NE(m.find("/node/nodes/lif1"), std::string::npos) << m;
  EXPECT_NE(m.find("names node 'lif'"), std::string::npos) << m;
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;
}

TEST(NirFiles, RefusesMissingAndNonHdf5Files) {
  const test_support::ScratchFolder folder("nir-files");
  EXPECT_NE(message_of<NirError>([&] { read_graph(folder.path() / "none.nir"); }).find("no such file"), std::string::npos);
  std::ofstream(folder.path() / "text.nir") << "not hdf5";
  EXPECT_NE(message_of<NirError>([&] { read_graph(folder.path() / "text.nir"); }).find("not an HDF5 file"),
            std::string::npos);
}

TEST(NirFiles, WhatIsWrittenReadsBackTheSame) {
  const test_support::ScratchFolder folder("nir-files");
  Graph g;
  g.add("in", "Input").set("shape", Array::vector({2}, true));
  g.add("w", "Linear").set("weight", Array::matrix(3, 2, {0.5, -1, 0.25, 2, 0, 4}));
  Node& lif = g.add("lif", "LIF");
  for (const char* p : {"tau", "r", "v_leak", "v_threshold", "v_reset"}) lif.set(p, Array::vector({0.125, 1, 2}));
  g.add("out", "Output").set("shape", Array::vector({3}, true));
  g.connect("in", "w");
  g.connect("w", "lif");
  g.connect("lif", "out");
  write_graph(g, folder.path() / "g.nir");
  const Graph back = read_graph(folder.path() / "g.nir");
  ASSERT_EQ(back.nodes.size(), 4u);
  EXPECT_EQ(back.node("w").at("weight").values, g.node("w").at("weight").values);
  EXPECT_EQ(back.node("w").at("weight").shape, g.node("w").at("weight").shape);
  EXPECT_FALSE(back.node("w").at("weight").integer);
  EXPECT_TRUE(back.node("out").at("shape").integer);
  EXPECT_EQ(back.node("lif").at("tau").values, (std::vector<double>{0.125, 1, 2}));
  ASSERT_EQ(back.edges.size(), 3u);
  EXPECT_EQ(back.edges[1].source, "w");
  EXPECT_EQ(back.edges[1].target, "lif");
}

TEST(NirFiles, NestedGraphsReadBack) {
  const test_support::ScratchFolder folder("nir-files");
  auto inner = std::make_shared<Graph>();
  inner->add("i", "Input").set("shape", Array::vector({1}, true));
  inner->add("o", "Output").set("shape", Array::vector({1}, true));
  inner->connect("i", "o");
  Graph g;
  g.add("in", "Input").set("shape", Array::vector({1}, true));
  g.add("sub", "NIRGraph").subgraph = inner;
  g.connect("in", "sub");
  write_graph(g, folder.path() / "g.nir");
  const Graph back = read_graph(folder.path() / "g.nir");
  ASSERT_TRUE(back.node("sub").subgraph);
  EXPECT_EQ(back.node("sub").subgraph->edges.size(), 1u);
  EXPECT_EQ(back.node("sub").subgraph->node("o").type, "Output");
}

TEST(NirFiles, RefusesToWriteAnEdgeToAMissingNode) {
  const test_support::ScratchFolder folder("nir-files");
  Graph g;
  g.add("in", "Input").set("shape", Array::vector({1}, true));
  g.connect("in", "nowhere");
  const std::string m = message_of<NirError>([&] { write_graph(g, folder.path() / "g.nir"); });
  EXPECT_NE(m.find("names node 'nowhere'"), std::string::npos) << m;
}

}  // namespace
}  // namespace neuroshard::nir
