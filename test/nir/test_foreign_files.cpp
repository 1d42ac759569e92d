// Files NIR's reader accepts from writers other than h5py, written here with HDF5's C API:
// fixed-length ASCII strings, float64 parameters, int32 shapes, no /version, no compression.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "../support/scratch_folder.hpp"
#include "neuroshard/nir/graph.hpp"
#include "neuroshard/nir/lowering.hpp"

namespace neuroshard::nir {
namespace {

void fixed_strings(hid_t parent, const char* name, const std::vector<std::string>& values, std::vector<hsize_t> dims) {
  std::size_t length = 1;
  for (const auto& v : values) length = std::max(length, v.size());
  std::string packed;
  for (const auto& v : values) packed += v + std::string(length - v.size(), '\0');
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, length);
  H5Tset_strpad(type, H5T_STR_NULLPAD);
  const hid_t space = dims.empty() ? H5Screate(H5S_SCALAR) : H5Screate_simple(int(dims.size()), dims.data(), nullptr);
  const hid_t set = H5Dcreate2(parent, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, packed.data());
  H5Dclose(set);
  H5Sclose(space);
  H5Tclose(type);
}

template <class T>
void numbers(hid_t parent, const char* name, hid_t file_type, hid_t memory_type, const std::vector<T>& values) {
  const hsize_t n = values.size();
  const hid_t space = H5Screate_simple(1, &n, nullptr);
  const hid_t set = H5Dcreate2(parent, name, file_type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(set, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  H5Dclose(set);
  H5Sclose(space);
}

hid_t group(hid_t parent, const char* name) { return H5Gcreate2(parent, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT); }

TEST(NirForeignFiles, FixedLengthStringsFloat64AndInt32AreRead) {
  const test_support::ScratchFolder folder("nir-foreign");
  const std::string file = (folder.path() / "foreign.nir").string();
  const hid_t f = H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const hid_t node = group(f, "node");
  fixed_strings(node, "type", {"NIRGraph"}, {});
  const hid_t nodes = group(node, "nodes");
  const hid_t in = group(nodes, "in");
  fixed_strings(in, "type", {"Input"}, {});
  numbers<std::int32_t>(in, "shape", H5T_STD_I32LE, H5T_NATIVE_INT32, {1});
  const hid_t lif = group(nodes, "lif");
  fixed_strings(lif, "type", {"LIF"}, {});  // no v_reset: 0
  for (const char* p : {"tau", "r", "v_threshold"}) numbers<double>(lif, p, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {0.5});
  numbers<double>(lif, "v_leak", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {0.0});
  const hid_t out = group(nodes, "out");
  fixed_strings(out, "type", {"Output"}, {});
  numbers<std::int32_t>(out, "shape", H5T_STD_I32LE, H5T_NATIVE_INT32, {1});
  fixed_strings(node, "edges", {"in", "lif", "lif", "out"}, {2, 2});
  for (hid_t g : {out, lif, in, nodes, node}) H5Gclose(g);
  H5Fclose(f);

  const Graph g = read_graph(file);
  EXPECT_EQ(g.node("lif").type, "LIF");
  EXPECT_EQ(g.node("in").at("shape").values, std::vector<double>{1});
  EXPECT_TRUE(g.node("in").at("shape").integer);
  EXPECT_EQ(g.node("lif").at("tau").values, std::vector<double>{0.5});
  ASSERT_EQ(g.edges.size(), 2u);
  EXPECT_EQ(g.edges[0].source, "in");
  EXPECT_EQ(g.edges[1].target, "out");
  EXPECT_NO_THROW(lower(g, 0.1));
}

}  // namespace
}  // namespace neuroshard::nir
