// The graph's lookups and consistency checks.
#include <fmt/format.h>

#include <functional>
#include <numeric>

#include "neuroshard/nir/graph.hpp"

namespace neuroshard::nir {

Array Array::vector(std::vector<double> values, bool integer) {
  Array a;
  a.shape = {values.size()};
  a.values = std::move(values);
  a.integer = integer;
  return a;
}

Array Array::matrix(std::size_t rows, std::size_t cols, std::vector<double> row_major) {
  if (row_major.size() != rows * cols)
    throw NirError(fmt::format("a {}x{} matrix needs {} values, got {}", rows, cols, rows * cols, row_major.size()));
  Array a;
  a.shape = {rows, cols};
  a.values = std::move(row_major);
  return a;
}

std::size_t Array::size() const {
  return std::accumulate(shape.begin(), shape.end(), std::size_t{1}, std::multiplies<>());
}

const Array* Node::find(std::string_view parameter) const {
  for (const auto& [name, value] : parameters)
    if (name == parameter) return &value;
  return nullptr;
}

const Array& Node::at(std::string_view parameter) const {
  if (const Array* a = find(parameter)) return *a;
  throw NirError(fmt::format("node '{}' ({}) has no parameter '{}'", name, type, parameter));
}

void Node::set(std::string parameter, Array value) {
  for (auto& [name, existing] : parameters)
    if (name == parameter) {
      existing = std::move(value);
      return;
    }
  parameters.emplace_back(std::move(parameter), std::move(value));
}

const Node* Graph::find(std::string_view name) const {
  for (const auto& n : nodes)
    if (n.name == name) return &n;
  return nullptr;
}

const Node& Graph::node(std::string_view name) const {
  if (const Node* n = find(name)) return *n;
  std::string known;
  for (const auto& n : nodes) known += (known.empty() ? "" : ", ") + n.name;
  throw NirError(fmt::format("the graph has no node '{}'; its nodes are: {}", name, known));
}

Node& Graph::add(std::string name, std::string type) {
  if (find(name)) throw NirError(fmt::format("node name '{}' is used twice", name));
  nodes.push_back(Node{std::move(name), std::move(type), {}, nullptr});
  return nodes.back();
}

void Graph::connect(std::string source, std::string target) { edges.push_back({std::move(source), std::move(target)}); }

void Graph::validate(std::string_view where) const {
  for (const auto& e : edges)
    for (const auto& end : {e.source, e.target})
      if (!find(end))
        throw NirError(fmt::format("{}: edge ('{}', '{}') names node '{}', which the graph does not have", where,
                                   e.source, e.target, end));
  for (const auto& n : nodes)
    if (n.subgraph) n.subgraph->validate(fmt::format("{}/nodes/{}", where, n.name));
}

}  // namespace neuroshard::nir
