#pragma once
// A NIR file as plain data: named nodes (their type and parameter arrays) and directed edges, as
// NIR's own writer lays them out in HDF5 (docs/nir.md). Nothing here knows what the types mean:
// lowering.hpp turns a graph into a network, export.hpp a network into a graph.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "neuroshard/core/error.hpp"

namespace neuroshard::nir {

// A parameter: numbers with their shape (C order), or strings (for example Conv2d's "same").
struct Array {
  std::vector<std::size_t> shape;  // empty: a scalar
  std::vector<double> values;
  std::vector<std::string> text;   // set instead of values for string datasets
  bool integer = false;            // written as int64 (Input and Output shapes), float32 otherwise

  static Array vector(std::vector<double> values, bool integer = false);
  static Array matrix(std::size_t rows, std::size_t cols, std::vector<double> row_major);
  std::size_t size() const;  // the product of the shape
};

struct Graph;

struct Node {
  std::string name, type;
  std::vector<std::pair<std::string, Array>> parameters;  // in the file's order (sorted by name)
  std::shared_ptr<const Graph> subgraph;                  // type "NIRGraph" only

  const Array* find(std::string_view parameter) const;
  // The parameter, or a NirError naming the node, its type and the parameter.
  const Array& at(std::string_view parameter) const;
  void set(std::string parameter, Array value);
};

struct Edge {
  std::string source, target;
};

struct Graph {
  std::vector<Node> nodes;
  std::vector<Edge> edges;  // in the file's order

  const Node* find(std::string_view name) const;
  const Node& node(std::string_view name) const;  // a NirError naming the known nodes otherwise
  Node& add(std::string name, std::string type);  // refuses a name used twice
  void connect(std::string source, std::string target);
  // Every edge names nodes the graph has, in nested graphs too; a NirError naming the edge otherwise.
  void validate(std::string_view where = "/node") const;
};

// A file that cannot be read as a NIR graph, or a graph that cannot be run or written.
class NirError : public ParameterError {
 public:
  using ParameterError::ParameterError;
};

// Reads what nir.write writes (and what NIR's reader accepts of other writers: fixed-length or
// variable-length strings, float32 or float64 parameters, integer shapes of any width, gzip or
// uncompressed datasets, no /version). Errors name the file, the node and the field.
Graph read_graph(const std::filesystem::path& file);
// Writes the layout of nir.write: /version, /node/type "NIRGraph", /node/nodes/<name>/{type,
// parameters} (float32 or int64 arrays, gzip), /node/edges as (E, 2) variable-length UTF-8 strings.
void write_graph(const Graph& graph, const std::filesystem::path& file);

// The version written to /version: NIR's format as of its release 1.0.
inline constexpr std::string_view kWrittenVersion = "1.0.0";

}  // namespace neuroshard::nir
