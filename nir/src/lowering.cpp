// NIR graph -> NetworkSpec (lowering.hpp).
#include "neuroshard/nir/lowering.hpp"

#include <fmt/format.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "neuroshard/models/connectivity.hpp"
#include "neuroshard/models/nir_neurons.hpp"
#include "neuroshard/models/spike_list_source.hpp"
#include "neuroshard/nir/evaluation_order.hpp"
#include "neuroshard/nir/graded_projection.hpp"

namespace neuroshard::nir {

namespace {

enum class Role { Input, Neuron, Output, Operator };

Role role_of(const Node& node) {
  const std::string& t = node.type;
  if (t == "Input") return Role::Input;
  if (t == "Output") return Role::Output;
  if (t == "LIF" || t == "IF" || t == "CubaLIF" || t == "LI") return Role::Neuron;
  if (t == "Linear" || t == "Affine" || t == "Scale" || t == "Delay") return Role::Operator;
  if (t == "NIRGraph")
    throw NirError(fmt::format("node '{}' is a nested NIRGraph, which neuroshard cannot run; flatten the graph", node.name));
  throw NirError(fmt::format("node '{}' has type {}, which neuroshard cannot run (it runs Input, Output, Linear, "
                             "Affine, Scale, Delay, LIF, IF, CubaLIF and LI)",
                             node.name, t));
}

std::size_t product(const Array& a) {
  std::size_t n = 1;
  for (double v : a.values) n *= static_cast<std::size_t>(v);
  return n;
}

// One way from a node to the target being wired: weights (target x the node's outputs) and the
// steps it adds (Delay nodes and delayed edges).
struct Term {
  std::size_t delay_steps;
  Eigen::MatrixXd weights;
};

// What reaches one target from one source population with one delay.
struct Contribution {
  std::string source, target;
  std::size_t delay_steps;  // from the graph: Delay nodes and delayed edges
  Eigen::MatrixXd weights;  // target x source
};

class Lowering {
 public:
  Lowering(const Graph& graph, double dt, double time_unit_ms)
      : graph_(graph), dt_(dt), unit_(time_unit_ms), order_(same_step_order(graph)) {
    if (!(dt > 0) || !std::isfinite(dt)) throw NirError(fmt::format("dt must be > 0, got {}", dt));
    for (const auto& n : graph_.nodes) role_of(n);  // unsupported nodes first: they explain everything else
    for (std::size_t k = 0; k < order_.nodes.size(); ++k) position_[order_.nodes[k]] = k;
    for (std::size_t j = 0; j < graph_.edges.size(); ++j) incoming_[graph_.edges[j].target].push_back(j);
    check_edges();
  }

  NetworkSpec lower() {
    for (const auto& name : order_.nodes) {
      const Node& node = graph_.node(name);
      const Role role = role_of(node);
      if (role != Role::Neuron && role != Role::Output) continue;
      for (std::size_t j : incoming_[name])
        walk(graph_.edges[j].source, {Term{order_.delayed[j] ? 1u : 0u, Eigen::MatrixXd::Identity(inputs(node), inputs(node))}},
             name, {});
    }
    NetworkSpec spec;
    spec.partition.dt_ms = step_ms(dt_, unit_);
    spec.partition.schedule = Schedule::ByPopulation;
    for (const auto& affine : late_biases_) spec.add_population<models::NirConstantSource>(bias_source(affine), 1);
    for (const auto& name : order_.nodes) add_population(spec, graph_.node(name));
    add_projections(spec);
    return spec;
  }

 private:
  [[noreturn]] static void fail(const Node& node, const std::string& what) {
    throw NirError(fmt::format("node '{}' ({}): {}", node.name, node.type, what));
  }

  const Array& matrix(const Node& node) const {
    const Array& w = node.at("weight");
    if (w.shape.size() != 2) fail(node, fmt::format("weight must be 2-D (out, in), got {} dimensions", w.shape.size()));
    return w;
  }

  std::size_t neurons(const Node& node) const { return node.at("r").size(); }

  std::size_t outputs(const Node& node) const {
    switch (role_of(node)) {
      case Role::Input: return product(node.at("shape"));
      case Role::Output: return product(node.at("shape"));
      case Role::Neuron: return neurons(node);
      case Role::Operator: break;
    }
    if (node.type == "Linear" || node.type == "Affine") return matrix(node).shape[0];
    return node.at(node.type == "Scale" ? "scale" : "delay").size();
  }
  std::size_t inputs(const Node& node) const {
    if (node.type == "Linear" || node.type == "Affine") return matrix(node).shape[1];
    return outputs(node);
  }

  void check_edges() const {
    for (const auto& e : graph_.edges) {
      const Node& a = graph_.node(e.source);
      const Node& b = graph_.node(e.target);
      if (role_of(b) == Role::Input)
        throw NirError(fmt::format("edge ('{}', '{}') leads into an Input node", e.source, e.target));
      if (role_of(a) == Role::Output)
        throw NirError(fmt::format("edge ('{}', '{}') leaves an Output node", e.source, e.target));
      if (outputs(a) != inputs(b))
        throw NirError(fmt::format("edge ('{}', '{}'): {} gives {} values, {} takes {}", e.source, e.target, e.source,
                                   outputs(a), e.target, inputs(b)));
    }
  }

  // Follows the graph backwards from `target` through operator nodes to the populations feeding it.
  void walk(const std::string& name, std::vector<Term> terms, const std::string& target, std::set<std::string> on_path) {
    const Node& node = graph_.node(name);
    if (role_of(node) != Role::Operator) {
      for (auto& t : terms) contributions_.push_back({name, target, t.delay_steps, std::move(t.weights)});
      return;
    }
    if (!on_path.insert(name).second)
      fail(node, fmt::format("is on a cycle of Linear, Affine, Scale or Delay nodes without a neuron, into '{}'", target));
    terms = through(node, std::move(terms), target);
    for (std::size_t j : incoming_[name]) {
      std::vector<Term> shifted = terms;
      if (order_.delayed[j])
        for (auto& t : shifted) ++t.delay_steps;
      walk(graph_.edges[j].source, std::move(shifted), target, on_path);
    }
  }

  // The terms seen from the input side of an operator node; Affine biases go to the target.
  std::vector<Term> through(const Node& node, std::vector<Term> terms, const std::string& target) {
    const std::string& type = node.type;
    if (type == "Linear" || type == "Affine") {
      const Array& w = matrix(node);
      const Eigen::MatrixXd W = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          w.values.data(), Eigen::Index(w.shape[0]), Eigen::Index(w.shape[1]));
      if (type == "Affine") add_bias(node, terms, target);
      for (auto& t : terms) t.weights = t.weights * W;
      return terms;
    }
    if (type == "Scale") {
      const auto& s = node.at("scale").values;
      for (auto& t : terms) t.weights = t.weights * Eigen::Map<const Eigen::VectorXd>(s.data(), Eigen::Index(s.size())).asDiagonal();
      return terms;
    }
    // Delay: one term per distinct delay, each through the channels that have it.
    std::map<std::size_t, Eigen::VectorXd> masks;
    const auto& delays = node.at("delay").values;
    for (std::size_t k = 0; k < delays.size(); ++k) {
      const double steps = std::nearbyint(delays[k] / dt_);
      if (!(steps >= 0)) fail(node, fmt::format("delay[{}] = {} is negative", k, delays[k]));
      auto [it, added] = masks.try_emplace(std::size_t(steps), Eigen::VectorXd::Zero(Eigen::Index(delays.size())));
      it->second[Eigen::Index(k)] = 1.0;
    }
    std::vector<Term> split;
    for (const auto& t : terms)
      for (const auto& [steps, mask] : masks) split.push_back({t.delay_steps + steps, t.weights * mask.asDiagonal()});
    return split;
  }

  void add_bias(const Node& node, const std::vector<Term>& terms, const std::string& target) {
    const auto& b = node.at("bias").values;
    const Eigen::Map<const Eigen::VectorXd> bias(b.data(), Eigen::Index(b.size()));
    for (const auto& t : terms) {
      const Eigen::VectorXd reaching = t.weights * bias;
      if (reaching.isZero(0.0)) continue;
      if (t.delay_steps > 0) {  // it starts late: spikes of an always-on source, delayed
        late_biases_.insert(node.name);
        contributions_.push_back({bias_source(node.name), target, t.delay_steps, reaching});
        continue;
      }
      auto& total = bias_[target];
      if (total.size() == 0) total = Eigen::VectorXd::Zero(reaching.size());
      total += reaching;
    }
  }

  static std::string bias_source(const std::string& affine) { return "bias:" + affine; }

  std::vector<double> per_neuron(const Node& node, std::string_view parameter, std::size_t n, bool optional = false) const {
    const Array* a = node.find(parameter);
    if (!a && optional) return {};
    if (!a) fail(node, fmt::format("no parameter '{}'", parameter));
    if (a->values.size() != n)
      fail(node, fmt::format("'{}' has {} values, expected {} (one per neuron, as r)", parameter, a->values.size(), n));
    return a->values;
  }

  std::vector<double> bias_of(const std::string& name) const {
    auto it = bias_.find(name);
    if (it == bias_.end()) return {};
    return {it->second.data(), it->second.data() + it->second.size()};
  }

  void add_population(NetworkSpec& spec, const Node& node) {
    const std::string& t = node.type;
    const std::size_t n = role_of(node) == Role::Operator ? 0 : outputs(node);
    auto p = [&](std::string_view parameter, bool optional = false) { return per_neuron(node, parameter, n, optional); };
    if (t == "Input") {
      spec.add_population<models::SpikeListSource>(node.name, n);
    } else if (t == "Output") {
      spec.add_population<models::NirReadout>(node.name, n);
      std::vector<Index> all(n);
      for (std::size_t k = 0; k < n; ++k) all[k] = static_cast<Index>(k);
      spec.monitor({MonitorKind::State, node.name, "u", all});
    } else if (t == "LIF") {
      spec.add_population<models::NirLif>(
          node.name, n, {p("tau"), p("r"), p("v_leak"), p("v_threshold"), p("v_reset", true), bias_of(node.name), unit_});
    } else if (t == "IF") {
      spec.add_population<models::NirIf>(node.name, n,
                                         {p("r"), p("v_threshold"), p("v_reset", true), bias_of(node.name), unit_});
    } else if (t == "CubaLIF") {
      spec.add_population<models::NirCubaLif>(node.name, n,
                                              {p("tau_syn"), p("tau_mem"), p("r"), p("v_leak"), p("v_threshold"),
                                               p("w_in"), p("v_reset", true), bias_of(node.name), unit_});
    } else if (t == "LI") {
      spec.add_population<models::NirLi>(node.name, n, {p("tau"), p("r"), p("v_leak"), bias_of(node.name), unit_});
    } else {
      return;  // an operator: its effect is in the projections
    }
    if (t == "LIF" || t == "IF" || t == "CubaLIF") spec.monitor({MonitorKind::Spikes, node.name});
  }

  // The engine adds one step to a projection into a population that ran before its source this
  // step (or into itself): a delayed edge's step, or one taken from the delay.
  void add_projections(NetworkSpec& spec) {
    std::map<std::tuple<std::string, std::string, std::size_t>, Eigen::MatrixXd> merged;
    std::size_t longest = 0;
    for (auto& c : contributions_) {
      // The bias sources run first.
      const bool bias = !graph_.find(c.source);
      const std::size_t latency = !bias && position_.at(c.source) >= position_.at(c.target) ? 1 : 0;
      if (c.delay_steps < latency)
        throw NirError(fmt::format("internal: '{}' -> '{}' would need a negative delay", c.source, c.target));
      const std::size_t steps = c.delay_steps - latency;
      longest = std::max(longest, steps);
      auto [it, added] = merged.try_emplace({c.source, c.target, steps}, Eigen::MatrixXd::Zero(c.weights.rows(), c.weights.cols()));
      it->second += c.weights;
    }
    spec.partition.max_delay_ms = double(longest + 1) * spec.partition.dt_ms;
    for (const auto& [key, weights] : merged) {
      const auto& [source, target, steps] = key;
      if (weights.isZero(0.0)) continue;
      const Eigen::MatrixXf w = weights.transpose().cast<float>();  // sources x targets
      const Node* from = graph_.find(source);  // none: a bias source
      if (from && from->type == "LI") {
        if (steps > 0)
          throw NirError(fmt::format("node '{}' (LI): its values reach '{}' {} steps late (through a Delay); neuroshard "
                                     "runs the graded outputs of LI nodes without delays only",
                                     source, target, steps));
        spec.connect(source, target, "u", GradedDense{w});
      } else {
        spec.connect(source, target, "u", models::Dense{w, {}, double(steps) * spec.partition.dt_ms});
      }
    }
  }

  const Graph& graph_;
  double dt_, unit_;
  EvaluationOrder order_;
  std::map<std::string, std::size_t> position_;
  std::map<std::string, std::vector<std::size_t>> incoming_;
  std::map<std::string, Eigen::VectorXd> bias_;     // per target, the biases that reach it at once
  std::set<std::string> late_biases_;               // Affine nodes whose bias reaches a target late
  std::vector<Contribution> contributions_;
};

}  // namespace

double step_ms(double dt, double time_unit_ms) {
  double ms = dt * time_unit_ms;
  for (int k = 0; k < 16 && ms / time_unit_ms != dt; ++k)
    ms = std::nextafter(ms, ms / time_unit_ms < dt ? std::numeric_limits<double>::infinity() : 0.0);
  return ms;
}

NetworkSpec lower(const Graph& graph, double dt, double time_unit_ms) { return Lowering(graph, dt, time_unit_ms).lower(); }

NetworkSpec load_nir(const std::filesystem::path& file, double dt, double time_unit_ms) {
  const Graph graph = read_graph(file);
  try {
    return lower(graph, dt, time_unit_ms);
  } catch (const NirError& e) {
    throw NirError(fmt::format("{}: {}", file.string(), e.what()));
  }
}

}  // namespace neuroshard::nir
