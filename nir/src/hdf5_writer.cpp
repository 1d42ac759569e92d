// Writes a NIR graph file with HDF5's C API, in the layout of nir.write.
#include <fmt/format.h>

#include <algorithm>
#include <string>
#include <vector>

#include "hdf5_handle.hpp"
#include "neuroshard/nir/graph.hpp"

namespace neuroshard::nir {

namespace {

using detail::Handle;

class Writer {
 public:
  explicit Writer(const std::filesystem::path& file) : file_(file.string()) {}

  void write(const Graph& graph) {
    detail::silence_hdf5_errors();
    graph.validate();
    Handle f(H5Fcreate(file_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    if (!f.valid()) throw NirError(fmt::format("{}: cannot create the file", file_));
    write_strings(f.get(), "version", {std::string(kWrittenVersion)}, {}, "/version");
    write_graph_group(f.get(), "node", graph, "/node");
    if (H5Fflush(f.get(), H5F_SCOPE_GLOBAL) < 0) fail("/", "cannot flush the file");
  }

 private:
  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw NirError(fmt::format("{}: {}: {}", file_, path, what));
  }

  Handle create_group(hid_t parent, const std::string& name, const std::string& path) const {
    Handle g(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    if (!g.valid()) fail(path, "cannot create the group");
    return g;
  }

  static Handle space_of(const std::vector<hsize_t>& dims) {
    return dims.empty() ? Handle(H5Screate(H5S_SCALAR), H5Sclose)
                        : Handle(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
  }

  // h5py.string_dtype(): variable-length, UTF-8, null-terminated.
  void write_strings(hid_t parent, const std::string& name, const std::vector<std::string>& strings,
                     const std::vector<hsize_t>& dims, const std::string& path) const {
    Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type.get(), H5T_VARIABLE);
    H5Tset_cset(type.get(), H5T_CSET_UTF8);
    H5Tset_strpad(type.get(), H5T_STR_NULLTERM);
    Handle space = space_of(dims);
    Handle dataset(H5Dcreate2(parent, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                   H5Dclose);
    if (!dataset.valid()) fail(path, "cannot create the dataset");
    std::vector<const char*> pointers;
    for (const auto& s : strings) pointers.push_back(s.c_str());
    if (!pointers.empty() && H5Dwrite(dataset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, pointers.data()) < 0)
      fail(path, "cannot write the strings");
  }

  // Numbers as float32 (int64 for integer arrays), gzip level 4 in one chunk as h5py chunks
  // small arrays; scalars contiguous.
  void write_array(hid_t parent, const std::string& name, const Array& a, const std::string& path) const {
    if (!a.text.empty()) {
      write_strings(parent, name, a.text, {a.shape.begin(), a.shape.end()}, path);
      return;
    }
    if (a.values.size() != a.size())
      fail(path, fmt::format("{} values for the shape of {} elements", a.values.size(), a.size()));
    const std::vector<hsize_t> dims(a.shape.begin(), a.shape.end());
    Handle space = space_of(dims);
    Handle properties(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    const bool chunked = !dims.empty() && a.size() > 0;
    if (chunked) {
      H5Pset_chunk(properties.get(), static_cast<int>(dims.size()), dims.data());
      H5Pset_deflate(properties.get(), 4);
    }
    const hid_t file_type = a.integer ? H5T_STD_I64LE : H5T_IEEE_F32LE;
    Handle dataset(H5Dcreate2(parent, name.c_str(), file_type, space.get(), H5P_DEFAULT, properties.get(), H5P_DEFAULT),
                   H5Dclose);
    if (!dataset.valid()) fail(path, "cannot create the dataset");
    if (!a.values.empty() &&
        H5Dwrite(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, a.values.data()) < 0)
      fail(path, "cannot write the values");
  }

  void write_graph_group(hid_t parent, const std::string& name, const Graph& graph, const std::string& path) const {
    Handle group = create_group(parent, name, path);
    write_strings(group.get(), "type", {"NIRGraph"}, {}, path + "/type");
    Handle nodes = create_group(group.get(), "nodes", path + "/nodes");
    for (const auto& node : graph.nodes) {
      const std::string node_path = path + "/nodes/" + node.name;
      if (node.subgraph) {
        write_graph_group(nodes.get(), node.name, *node.subgraph, node_path);
        continue;
      }
      Handle g = create_group(nodes.get(), node.name, node_path);
      write_strings(g.get(), "type", {node.type}, {}, node_path + "/type");
      for (const auto& [parameter, value] : node.parameters)
        write_array(g.get(), parameter, value, node_path + "/" + parameter);
    }
    std::vector<std::string> ends;
    for (const auto& e : graph.edges) {
      ends.push_back(e.source);
      ends.push_back(e.target);
    }
    write_strings(group.get(), "edges", ends, {graph.edges.size(), 2}, path + "/edges");
  }

  std::string file_;
};

}  // namespace

void write_graph(const Graph& graph, const std::filesystem::path& file) { Writer(file).write(graph); }

}  // namespace neuroshard::nir
