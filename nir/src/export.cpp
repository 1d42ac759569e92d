// NetworkSpec -> NIR graph (export.hpp).
#include "neuroshard/nir/export.hpp"

#include <fmt/format.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "neuroshard/models/connectivity.hpp"
#include "neuroshard/models/nir_neurons.hpp"
#include "neuroshard/models/poisson_source.hpp"
#include "neuroshard/models/spike_list_source.hpp"
#include "neuroshard/nir/graded_projection.hpp"

namespace neuroshard::nir {

namespace {

constexpr double kSecondMs = 1000.0;  // NIR files are written in seconds

Array values(const std::vector<double>& v) { return Array::vector(v); }

// A model's times in seconds.
Array seconds(std::vector<double> v, double time_unit_ms) {
  for (double& x : v) x *= time_unit_ms / kSecondMs;
  return Array::vector(std::move(v));
}

std::vector<double> or_zeros(const std::vector<double>& v, std::size_t n) { return v.empty() ? std::vector<double>(n, 0.0) : v; }

[[noreturn]] void fail_population(const PopulationSpec& p, const std::string& what) {
  throw NirError(fmt::format("population '{}' ({}): {}", p.name, p.model.name(), what));
}

// v_leak with the bias folded in (a model whose input only ever appears as R u).
std::vector<double> leak_with_bias(const std::vector<double>& v_leak, const std::vector<double>& r,
                                   const std::vector<double>& bias) {
  std::vector<double> out = v_leak;
  for (std::size_t k = 0; k < bias.size() && k < out.size(); ++k) out[k] += r[k] * bias[k];
  return out;
}

void require_no_bias(const PopulationSpec& p, const std::vector<double>& bias) {
  for (double b : bias)
    if (b != 0) fail_population(p, "a bias cannot be written for this NIR type (its input is not only R u)");
}

void add_node(Graph& graph, const PopulationSpec& p) {
  const ModelSpec& m = p.model;
  const std::size_t n = p.size;
  if (m.is<models::SpikeListSource>() || m.is<models::PoissonSource>()) {
    graph.add(p.name, "Input").set("shape", Array::vector({double(n)}, true));
  } else if (m.is<models::NirReadout>()) {
    graph.add(p.name, "Output").set("shape", Array::vector({double(n)}, true));
  } else if (m.is<models::NirLif>()) {
    const auto& q = m.parameters<models::NirLif>();
    Node& node = graph.add(p.name, "LIF");
    node.set("tau", seconds(q.tau, q.time_unit_ms));
    node.set("r", values(q.r));
    node.set("v_leak", values(leak_with_bias(q.v_leak, q.r, q.bias)));
    node.set("v_threshold", values(q.v_threshold));
    node.set("v_reset", values(or_zeros(q.v_reset, n)));
  } else if (m.is<models::NirIf>()) {
    const auto& q = m.parameters<models::NirIf>();
    require_no_bias(p, q.bias);
    Node& node = graph.add(p.name, "IF");
    // v += dt R u: R is per unit of time, so per second in the file.
    node.set("r", seconds(q.r, kSecondMs * kSecondMs / q.time_unit_ms));
    node.set("v_threshold", values(q.v_threshold));
    node.set("v_reset", values(or_zeros(q.v_reset, n)));
  } else if (m.is<models::NirCubaLif>()) {
    const auto& q = m.parameters<models::NirCubaLif>();
    require_no_bias(p, q.bias);
    Node& node = graph.add(p.name, "CubaLIF");
    node.set("tau_syn", seconds(q.tau_syn, q.time_unit_ms));
    node.set("tau_mem", seconds(q.tau_mem, q.time_unit_ms));
    node.set("r", values(q.r));
    node.set("v_leak", values(q.v_leak));
    node.set("v_threshold", values(q.v_threshold));
    node.set("v_reset", values(or_zeros(q.v_reset, n)));
    node.set("w_in", values(q.w_in));
  } else if (m.is<models::NirLi>()) {
    const auto& q = m.parameters<models::NirLi>();
    Node& node = graph.add(p.name, "LI");
    node.set("tau", seconds(q.tau, q.time_unit_ms));
    node.set("r", values(q.r));
    node.set("v_leak", values(leak_with_bias(q.v_leak, q.r, q.bias)));
  } else {
    fail_population(p, "NIR has no such model (NIR's LIF, IF, CubaLIF, LI and Output are models/nir_neurons.hpp)");
  }
}

// A projection as weights (targets x sources) and delays in ms (sources x targets, or empty: `delay_ms`).
struct Synapses {
  Eigen::MatrixXd weights;
  Eigen::MatrixXd delays_ms;
  double delay_ms = 0;
  bool identity = false;  // one to one, weight 1, no delay
};

Synapses synapses_of(const ProjectionSpec& j, std::size_t sources, std::size_t targets) {
  const Wiring& w = j.wiring;
  const auto rows = Eigen::Index(targets), cols = Eigen::Index(sources);
  Synapses s;
  if (w.is<models::Dense>()) {
    const auto& d = w.connectivity<models::Dense>();
    s.weights = d.weights.transpose().cast<double>();
    s.delays_ms = d.delays_ms.cast<double>();
    s.delay_ms = d.delay_ms;
  } else if (w.is<models::Sparse>()) {
    const auto& d = w.connectivity<models::Sparse>();
    s.weights = Eigen::MatrixXd::Zero(rows, cols);
    if (!d.delays_ms.empty()) s.delays_ms = Eigen::MatrixXd::Constant(cols, rows, std::nan(""));
    for (std::size_t src = 0; src + 1 < d.row_offsets.size(); ++src)
      for (std::uint32_t k = d.row_offsets[src]; k < d.row_offsets[src + 1]; ++k) {
        s.weights(Eigen::Index(d.targets[k]), Eigen::Index(src)) += d.weights[k];
        if (!d.delays_ms.empty()) s.delays_ms(Eigen::Index(src), Eigen::Index(d.targets[k])) = d.delays_ms[k];
      }
    s.delay_ms = d.delay_ms;
  } else if (w.is<models::OneToOne>()) {
    const auto& d = w.connectivity<models::OneToOne>();
    s.weights = Eigen::MatrixXd::Identity(rows, cols) * double(d.weight);
    s.delay_ms = d.delay_ms;
    s.identity = d.weight == 1.0f && d.delay_ms == 0;
  } else if (w.is<models::AllToAllButSelf>()) {
    const auto& d = w.connectivity<models::AllToAllButSelf>();
    s.weights = (Eigen::MatrixXd::Ones(rows, cols) - Eigen::MatrixXd::Identity(rows, cols)) * double(d.weight);
    s.delay_ms = d.delay_ms;
  } else if (w.is<GradedDense>()) {
    s.weights = w.connectivity<GradedDense>().weights.transpose().cast<double>();
  } else {
    throw NirError(fmt::format("projection {} -> {}: NIR cannot express its connectivity ({})", j.source, j.target, w.name()));
  }
  return s;
}

// One delay per source (ms), or a NirError when a source's synapses differ and delays are kept.
std::vector<double> per_source_delays(const ProjectionSpec& j, const Synapses& s, std::size_t sources,
                                      const ExportOptions& options) {
  std::vector<double> delays(sources, s.delay_ms);
  if (s.delays_ms.size() == 0) return delays;
  for (Eigen::Index src = 0; src < s.delays_ms.rows(); ++src) {
    double first = std::nan("");
    for (Eigen::Index t = 0; t < s.delays_ms.cols(); ++t) {
      const double d = s.delays_ms(src, t);
      if (std::isnan(d)) continue;  // no synapse
      if (std::isnan(first)) first = d;
      if (d != first) {
        if (options.drop_delays) return std::vector<double>(sources, 0.0);
        throw NirError(fmt::format("projection {} -> {}: source {} has synapses of different delays ({:g} and {:g} ms); NIR "
                                   "delays act per channel, so per-synapse delays cannot be written (drop them with "
                                   "--drop-delays)",
                                   j.source, j.target, src, first, d));
      }
    }
    delays[std::size_t(src)] = std::isnan(first) ? 0.0 : first;
  }
  return delays;
}

std::string unused_name(const Graph& graph, std::string name) {
  for (int k = 2; graph.find(name); ++k) name = fmt::format("{}_{}", name, k);
  return name;
}

void add_projection(Graph& graph, const NetworkSpec& spec, const ProjectionSpec& j, const ExportOptions& options) {
  const auto& source = spec.population(j.source);
  const auto& target = spec.population(j.target);
  const Synapses s = synapses_of(j, source.size, target.size);
  if (s.identity && target.model.is<models::NirReadout>()) {
    graph.connect(j.source, j.target);
    return;
  }
  std::string from = j.source;
  const std::vector<double> delays = per_source_delays(j, s, source.size, options);
  if (std::any_of(delays.begin(), delays.end(), [](double d) { return d != 0; })) {
    std::vector<double> delay_s(delays);
    for (double& d : delay_s) d /= kSecondMs;
    const std::string name = unused_name(graph, j.source + "_to_" + j.target + "_delay");
    graph.add(name, "Delay").set("delay", Array::vector(delay_s));
    graph.connect(from, name);
    from = name;
  }
  const std::string name = unused_name(graph, j.source + "_to_" + j.target);
  std::vector<double> row_major(std::size_t(s.weights.size()));
  for (Eigen::Index r = 0; r < s.weights.rows(); ++r)
    for (Eigen::Index c = 0; c < s.weights.cols(); ++c)
      row_major[std::size_t(r * s.weights.cols() + c)] = s.weights(r, c);
  graph.add(name, "Linear").set("weight", Array::matrix(target.size, source.size, std::move(row_major)));
  graph.connect(from, name);
  graph.connect(name, j.target);
}

}  // namespace

Graph to_graph(const NetworkSpec& spec, const ExportOptions& options) {
  spec.validate();
  Graph graph;
  for (const auto& p : spec.populations) add_node(graph, p);
  for (const auto& j : spec.projections) add_projection(graph, spec, j, options);
  return graph;
}

void write_nir(const NetworkSpec& spec, const std::filesystem::path& file, const ExportOptions& options) {
  write_graph(to_graph(spec, options), file);
}

}  // namespace neuroshard::nir
