#include "neuroshard/nir/evaluation_order.hpp"

#include <algorithm>
#include <functional>
#include <map>
#include <queue>

namespace neuroshard::nir {

EvaluationOrder same_step_order(const Graph& graph) {
  std::map<std::string, std::vector<std::pair<std::string, std::size_t>>> successors;  // (target, edge)
  for (const auto& n : graph.nodes) successors[n.name];
  for (std::size_t j = 0; j < graph.edges.size(); ++j)
    successors[graph.edges[j].source].emplace_back(graph.edges[j].target, j);
  for (auto& [name, list] : successors) std::sort(list.begin(), list.end());

  EvaluationOrder result;
  result.delayed.assign(graph.edges.size(), false);

  // Depth-first walk, iterative; an edge into a node on the walk's stack is a back edge.
  enum class Mark { New, OnStack, Done };
  std::map<std::string, Mark> mark;
  std::vector<std::string> starts;
  for (const auto& [name, list] : successors)
    if (graph.node(name).type == "Input") starts.push_back(name);
  for (const auto& [name, list] : successors) starts.push_back(name);
  for (const auto& start : starts) {
    if (mark[start] != Mark::New) continue;
    mark[start] = Mark::OnStack;
    std::vector<std::pair<std::string, std::size_t>> stack{{start, 0}};  // (node, next successor)
    while (!stack.empty()) {
      auto& [node, next] = stack.back();
      const auto& list = successors[node];
      bool descended = false;
      while (next < list.size() && !descended) {
        const auto& [target, edge] = list[next++];
        if (mark[target] == Mark::OnStack)
          result.delayed[edge] = true;
        else if (mark[target] == Mark::New) {
          mark[target] = Mark::OnStack;
          stack.emplace_back(target, 0);
          descended = true;
        }
      }
      if (!descended) {
        mark[stack.back().first] = Mark::Done;
        stack.pop_back();
      }
    }
  }

  // Kahn's topological sort of the edges left, ties broken by name.
  std::map<std::string, std::size_t> in_degree;
  for (const auto& [name, list] : successors) in_degree[name] = 0;
  for (std::size_t j = 0; j < graph.edges.size(); ++j)
    if (!result.delayed[j]) ++in_degree[graph.edges[j].target];
  std::priority_queue<std::string, std::vector<std::string>, std::greater<>> ready;
  for (const auto& [name, degree] : in_degree)
    if (degree == 0) ready.push(name);
  while (!ready.empty()) {
    std::string node = ready.top();
    ready.pop();
    for (const auto& [target, edge] : successors[node])
      if (!result.delayed[edge] && --in_degree[target] == 0) ready.push(target);
    result.nodes.push_back(std::move(node));
  }
  return result;
}

}  // namespace neuroshard::nir
