// Reads a NIR graph file with HDF5's C API.
#include <fmt/format.h>

#include <algorithm>
#include <string>
#include <system_error>
#include <vector>

#include "hdf5_handle.hpp"
#include "neuroshard/nir/graph.hpp"

namespace neuroshard::nir {

namespace {

using detail::Handle;

// Reading one file: every error names it and the HDF5 path being read.
class Reader {
 public:
  explicit Reader(const std::filesystem::path& file) : file_(file.string()) {}

  Graph read() {
    detail::silence_hdf5_errors();
    std::error_code error;
    if (!std::filesystem::is_regular_file(file_, error)) throw NirError(fmt::format("{}: no such file", file_));
    if (H5Fis_hdf5(file_.c_str()) <= 0) throw NirError(fmt::format("{}: not an HDF5 file", file_));
    Handle f(H5Fopen(file_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    if (!f.valid()) throw NirError(fmt::format("{}: cannot open as HDF5", file_));
    if (!has(f.get(), "node")) fail("/node", "no group 'node' (the top-level NIRGraph)");
    Handle node = open_group(f.get(), "node", "/node");
    Graph graph = read_graph_group(node.get(), "/node");
    try {
      graph.validate();
    } catch (const NirError& e) {
      throw NirError(fmt::format("{}: {}", file_, e.what()));
    }
    return graph;
  }

 private:
  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw NirError(fmt::format("{}: {}: {}", file_, path, what));
  }

  static bool has(hid_t group, const std::string& name) { return H5Lexists(group, name.c_str(), H5P_DEFAULT) > 0; }

  Handle open_group(hid_t parent, const std::string& name, const std::string& path) const {
    Handle g(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), H5Gclose);
    if (!g.valid()) fail(path, "not a group");
    return g;
  }

  // The members of a group, sorted by name (h5py's files do not track creation order).
  std::vector<std::string> members(hid_t group, const std::string& path) const {
    std::vector<std::string> names;
    auto collect = [](hid_t, const char* name, const H5L_info_t*, void* out) -> herr_t {
      static_cast<std::vector<std::string>*>(out)->emplace_back(name);
      return 0;
    };
    hsize_t index = 0;
    if (H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, &index, collect, &names) < 0) fail(path, "cannot list members");
    std::sort(names.begin(), names.end());
    return names;
  }

  bool is_group(hid_t parent, const std::string& name) const {
    Handle object(H5Oopen(parent, name.c_str(), H5P_DEFAULT), H5Oclose);
    return object.valid() && H5Iget_type(object.get()) == H5I_GROUP;
  }

  static std::vector<std::size_t> shape_of(hid_t space) {
    const int rank = H5Sget_simple_extent_ndims(space);
    std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
    if (rank > 0) H5Sget_simple_extent_dims(space, dims.data(), nullptr);
    return {dims.begin(), dims.end()};
  }

  // A string dataset of any shape: variable- or fixed-length, ASCII or UTF-8.
  std::vector<std::string> read_strings(hid_t dataset, const std::string& path, std::vector<std::size_t>* shape) const {
    Handle type(H5Dget_type(dataset), H5Tclose);
    if (H5Tget_class(type.get()) != H5T_STRING) fail(path, "not a string dataset");
    Handle space(H5Dget_space(dataset), H5Sclose);
    const auto count = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space.get()));
    if (shape) *shape = shape_of(space.get());
    std::vector<std::string> out;
    Handle memory(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_cset(memory.get(), H5Tget_cset(type.get()));
    if (H5Tis_variable_str(type.get()) > 0) {
      H5Tset_size(memory.get(), H5T_VARIABLE);
      std::vector<char*> buffer(count, nullptr);
      if (count > 0 && H5Dread(dataset, memory.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data()) < 0)
        fail(path, "cannot read the strings");
      for (char* s : buffer) out.emplace_back(s ? s : "");
      if (count > 0) H5Dvlen_reclaim(memory.get(), space.get(), H5P_DEFAULT, buffer.data());
    } else {
      const std::size_t length = H5Tget_size(type.get());
      H5Tset_size(memory.get(), length);
      H5Tset_strpad(memory.get(), H5T_STR_NULLPAD);
      std::vector<char> buffer(count * length);
      if (count > 0 && H5Dread(dataset, memory.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data()) < 0)
        fail(path, "cannot read the strings");
      for (std::size_t k = 0; k < count; ++k) {
        std::string s(buffer.data() + k * length, length);
        s.erase(std::find(s.begin(), s.end(), '\0'), s.end());
        while (!s.empty() && s.back() == ' ') s.pop_back();  // space-padded (Fortran style)
        out.push_back(std::move(s));
      }
    }
    return out;
  }

  std::string read_type(hid_t group, const std::string& path) const {
    if (!has(group, "type")) fail(path, "no dataset 'type'");
    Handle dataset(H5Dopen2(group, "type", H5P_DEFAULT), H5Dclose);
    if (!dataset.valid()) fail(path + "/type", "not a dataset");
    std::vector<std::size_t> shape;
    auto strings = read_strings(dataset.get(), path + "/type", &shape);
    if (!shape.empty()) fail(path + "/type", fmt::format("must be a scalar string, got an array of {} values", strings.size()));
    return strings.at(0);
  }

  Array read_array(hid_t dataset, const std::string& path) const {
    Handle type(H5Dget_type(dataset), H5Tclose);
    Handle space(H5Dget_space(dataset), H5Sclose);
    Array a;
    a.shape = shape_of(space.get());
    switch (H5Tget_class(type.get())) {
      case H5T_STRING: a.text = read_strings(dataset, path, nullptr); return a;
      case H5T_INTEGER: a.integer = true; [[fallthrough]];
      case H5T_FLOAT: break;
      default: fail(path, "holds neither numbers nor strings");
    }
    a.values.resize(a.size());
    if (!a.values.empty() && H5Dread(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, a.values.data()) < 0)
      fail(path, "cannot read the values (a filter this HDF5 lacks, such as h5py's lzf?)");
    return a;
  }

  Node read_node(hid_t parent, const std::string& name, const std::string& path) const {
    Handle group = open_group(parent, name, path);
    Node node{name, read_type(group.get(), path), {}, nullptr};
    if (node.type == "NIRGraph") {
      node.subgraph = std::make_shared<const Graph>(read_graph_group(group.get(), path));
      return node;
    }
    for (const auto& member : members(group.get(), path)) {
      if (member == "type" || member == "metadata") continue;
      const std::string member_path = path + "/" + member;
      if (is_group(group.get(), member)) fail(member_path, fmt::format("a group where node '{}' ({}) needs a dataset", name, node.type));
      Handle dataset(H5Dopen2(group.get(), member.c_str(), H5P_DEFAULT), H5Dclose);
      if (!dataset.valid()) fail(member_path, "cannot open the dataset");
      node.parameters.emplace_back(member, read_array(dataset.get(), member_path));
    }
    return node;
  }

  Graph read_graph_group(hid_t group, const std::string& path) const {
    const std::string type = read_type(group, path);
    if (type != "NIRGraph") fail(path + "/type", fmt::format("is '{}', expected 'NIRGraph'", type));
    Graph graph;
    if (!has(group, "nodes")) fail(path, "no group 'nodes'");
    Handle nodes = open_group(group, "nodes", path + "/nodes");
    for (const auto& name : members(nodes.get(), path + "/nodes"))
      graph.nodes.push_back(read_node(nodes.get(), name, path + "/nodes/" + name));
    if (!has(group, "edges")) fail(path, "no dataset 'edges'");
    Handle edges(H5Dopen2(group, "edges", H5P_DEFAULT), H5Dclose);
    std::vector<std::size_t> shape;
    const auto ends = read_strings(edges.get(), path + "/edges", &shape);
    if (!ends.empty() && (shape.size() != 2 || shape[1] != 2))
      fail(path + "/edges", fmt::format("must have the shape (E, 2), got {} values in {} dimensions", ends.size(), shape.size()));
    for (std::size_t k = 0; k + 1 < ends.size(); k += 2) graph.edges.push_back({ends[k], ends[k + 1]});
    return graph;
  }

  std::string file_;
};

}  // namespace

Graph read_graph(const std::filesystem::path& file) { return Reader(file).read(); }

}  // namespace neuroshard::nir
