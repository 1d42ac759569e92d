// Connectivity descriptions, plasticity rules, synapse matrices and projections. A matrix's
// weights are stored row by row, each row ordered by delay and then target; weights() gives them
// as sources x targets, a view of the storage itself where that is its layout (one delay per row).
#include "connectivity.hpp"

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <vector>

#include "neuroshard/models/all.hpp"
#include "parameters.hpp"

namespace neuroshard::python {

using namespace neuroshard::models;

namespace {

using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;

template <class T, class A>
std::vector<T> vector_of(const A& array) {
  return std::vector<T>(array.data(), array.data() + array.size());
}

// Sources x targets, from any matrix holding at most one synapse per pair (absent pairs read 0).
py::array_t<float> dense_copy(const SynapseMatrix& m) {
  py::array_t<float> dense({m.sources(), m.targets()});
  float* out = dense.mutable_data();
  std::fill(out, out + m.sources() * m.targets(), 0.f);
  std::vector<std::uint8_t> seen(m.sources() * m.targets(), 0);
  const auto w = m.weights();
  for (Index s = 0; s < m.sources(); ++s)
    for (std::uint32_t k = m.row_begin(s); k < m.row_end(s); ++k) {
      const std::size_t at = std::size_t{s} * m.targets() + m.target(k);
      if (seen[at]++)
        fail_parameter(
            "the synapse matrix holds more than one synapse from source {} to target {}: it has no sources x "
            "targets form (read its weights, target_ids and source_ids instead)",
            s, m.target(k));
      out[at] = w[k];
    }
  return dense;
}

// Every synapse's weight from a sources x targets array; the entries of absent pairs are unused.
void set_dense(SynapseMatrix& m, const FloatArray& dense) {
  if (dense.ndim() != 2 || static_cast<std::size_t>(dense.shape(0)) != m.sources() ||
      static_cast<std::size_t>(dense.shape(1)) != m.targets())
    fail_parameter("weights must be {} x {} (sources x targets), got an array of shape {}", m.sources(), m.targets(),
                   std::string(py::str(dense.attr("shape"))));
  const float* in = dense.data();
  auto w = m.weights();
  for (Index s = 0; s < m.sources(); ++s)
    for (std::uint32_t k = m.row_begin(s); k < m.row_end(s); ++k) w[k] = in[std::size_t{s} * m.targets() + m.target(k)];
}

py::array_t<Index> source_ids(const SynapseMatrix& m) {
  py::array_t<Index> ids(m.size());
  Index* out = ids.mutable_data();
  for (Index s = 0; s < m.sources(); ++s)
    for (std::uint32_t k = m.row_begin(s); k < m.row_end(s); ++k) out[k] = s;
  return ids;
}

// sources x targets: a view of the matrix's weights when its rows are whole and in target order,
// else a read-only copy (set_weights writes either way).
py::array weights_of(const SynapseMatrix& m, py::handle owner) {
  if (m.dense_rows()) {
    auto w = const_cast<SynapseMatrix&>(m).weights();
    return py::array_t<float>({m.sources(), m.targets()}, {m.targets() * sizeof(float), sizeof(float)}, w.data(),
                              owner);
  }
  py::array copy = dense_copy(m);
  make_read_only(copy);
  return copy;
}

template <class Projection>
void bind_matrix_projection(py::module_& m, const char* name, const char* doc) {
  py::class_<Projection, ProjectionBase>(m, name, doc)
      .def_property_readonly("matrix", py::overload_cast<>(&Projection::matrix),
                             py::return_value_policy::reference_internal)
      .def_property_readonly_static("plastic", [](py::object) { return Projection::plastic; })
      .def(
          "weights", [](py::object self) { return weights_of(self.cast<Projection&>().matrix(), self); },
          "The weights as sources x targets: a writeable view of the simulation's storage when every source reaches "
          "every target with one delay per source (matrix.dense_rows), else a read-only copy")
      .def(
          "set_weights", [](Projection& p, const FloatArray& w) { set_dense(p.matrix(), w); }, py::arg("weights"),
          "Sets every synapse's weight from a sources x targets array")
      .def_property_readonly("delivers_whole_rows", &Projection::delivers_whole_rows)
      .def("set_whole_row_delivery", &Projection::set_whole_row_delivery, py::arg("on"))
      .def_property_readonly("batches_learning", &Projection::batches_learning)
      .def("set_batched_learning", &Projection::set_batched_learning, py::arg("on"));
}

template <class Spec>
ProjectionBase& connect_matrix(Partition& partition, PopulationBase& source, PopulationBase& target,
                               std::string_view port, const Spec& spec, py::handle rule) {
  if (rule.is_none() || py::isinstance<StaticWeights>(rule)) return partition.connect(source, target, port, spec);
  if (py::isinstance<TraceStdp>(rule)) return partition.connect(source, target, port, spec, rule.cast<TraceStdp>());
  fail_parameter("connect: rule must be None, StaticWeights() or TraceStdp(...), got {}",
                 std::string(py::str(py::repr(rule))));
}

template <class Spec>
ProjectionBase& connect_uniform(Partition& partition, PopulationBase& source, PopulationBase& target,
                                std::string_view port, const Spec& spec, py::handle rule, const char* name) {
  if (!rule.is_none() && !py::isinstance<StaticWeights>(rule))
    fail_parameter("connect: {} connectivity has one fixed weight and takes no plasticity rule, got rule = {}", name,
                   std::string(py::str(py::repr(rule))));
  return partition.connect(source, target, port, spec);
}

}  // namespace

ProjectionBase& connect(Partition& partition, PopulationBase& source, PopulationBase& target, std::string_view port,
                        py::handle spec, py::handle rule) {
  if (py::isinstance<Dense>(spec))
    return connect_matrix(partition, source, target, port, spec.cast<const Dense&>(), rule);
  if (py::isinstance<Sparse>(spec))
    return connect_matrix(partition, source, target, port, spec.cast<const Sparse&>(), rule);
  if (py::isinstance<OneToOne>(spec))
    return connect_uniform(partition, source, target, port, spec.cast<const OneToOne&>(), rule, "OneToOne");
  if (py::isinstance<AllToAllButSelf>(spec))
    return connect_uniform(partition, source, target, port, spec.cast<const AllToAllButSelf&>(), rule,
                           "AllToAllButSelf");
  fail_parameter("connect: spec must be Dense, Sparse, OneToOne or AllToAllButSelf, got {}",
                 std::string(py::str(py::repr(spec))));
}

void bind_connectivity(py::module_& m) {
  py::class_<Dense>(m, "Dense", "Every source to every target; weights and delays_ms are sources x targets")
      .def(py::init([](Eigen::MatrixXf weights, std::optional<Eigen::MatrixXf> delays_ms, double delay_ms) {
             return Dense{std::move(weights), delays_ms ? std::move(*delays_ms) : Eigen::MatrixXf{}, delay_ms};
           }),
           py::arg("weights"), py::arg("delays_ms") = py::none(), py::arg("delay_ms") = 0.0,
           "delays_ms None: every synapse has delay_ms")
      .def_readwrite("weights", &Dense::weights)
      .def_readwrite("delays_ms", &Dense::delays_ms)
      .def_readwrite("delay_ms", &Dense::delay_ms);

  py::class_<Sparse>(m, "Sparse",
                     "Compressed sparse rows: the targets of source s are targets[row_offsets[s]:row_offsets[s + 1]] "
                     "(a scipy.sparse.csr_matrix's indptr, indices and data)")
      .def(py::init([](const py::array_t<std::uint32_t, py::array::c_style | py::array::forcecast>& row_offsets,
                       const py::array_t<Index, py::array::c_style | py::array::forcecast>& targets,
                       const FloatArray& weights, std::optional<FloatArray> delays_ms, double delay_ms) {
             return Sparse{vector_of<std::uint32_t>(row_offsets), vector_of<Index>(targets), vector_of<float>(weights),
                           delays_ms ? vector_of<float>(*delays_ms) : std::vector<float>{}, delay_ms};
           }),
           py::arg("row_offsets"), py::arg("targets"), py::arg("weights"), py::arg("delays_ms") = py::none(),
           py::arg("delay_ms") = 0.0, "delays_ms None: every synapse has delay_ms")
      .def_property_readonly("row_offsets", [](const Sparse& s) { return copy<std::uint32_t>(s.row_offsets); })
      .def_property_readonly("targets", [](const Sparse& s) { return copy<Index>(s.targets); })
      .def_property_readonly("weights", [](const Sparse& s) { return copy<float>(s.weights); })
      .def_property_readonly("delays_ms", [](const Sparse& s) { return copy<float>(s.delays_ms); })
      .def_readwrite("delay_ms", &Sparse::delay_ms);

  py::class_<OneToOne>(m, "OneToOne", "Source i to target i, one weight for all")
      .def(py::init([](float weight, double delay_ms) {
             return OneToOne{weight, delay_ms};
           }),
           py::arg("weight"), py::arg("delay_ms") = 0.0)
      .def_readwrite("weight", &OneToOne::weight)
      .def_readwrite("delay_ms", &OneToOne::delay_ms);

  py::class_<AllToAllButSelf>(m, "AllToAllButSelf", "Source i to every target j != i, one weight for all")
      .def(py::init([](float weight, double delay_ms) {
             return AllToAllButSelf{weight, delay_ms};
           }),
           py::arg("weight"), py::arg("delay_ms") = 0.0)
      .def_readwrite("weight", &AllToAllButSelf::weight)
      .def_readwrite("delay_ms", &AllToAllButSelf::delay_ms);

  py::class_<StaticWeights>(m, "StaticWeights", "The rule of a projection whose weights never change")
      .def(py::init<>());

  py::class_<TraceStdp>(m, "TraceStdp", "Trace-based STDP as in the reference implementation")
      .def(py::init([](const py::kwargs& parameters) {
             return TraceStdp(parameters_from<TraceStdp::Parameters>(parameters, "trace STDP"));
           }),
           "Parameters as keywords (TraceStdp.defaults lists them)")
      .def_property_readonly("parameters", [](const TraceStdp& rule) { return as_dict(rule.parameters()); })
      .def_property_readonly_static("defaults", [](py::object) { return as_dict(TraceStdp::Parameters{}); });

  py::class_<SynapseMatrix>(m, "SynapseMatrix",
                            "A projection's synapses, stored row by row (one row per source), each row ordered by "
                            "delay, then target")
      .def_property_readonly("sources", &SynapseMatrix::sources)
      .def_property_readonly("targets", &SynapseMatrix::targets)
      .def_property_readonly("size", &SynapseMatrix::size)
      .def("__len__", &SynapseMatrix::size)
      .def_property_readonly("max_delay_steps", &SynapseMatrix::max_delay_steps)
      .def_property_readonly("dense_rows", &SynapseMatrix::dense_rows,
                             "Every source reaches every target once, each row in target order: the storage is "
                             "sources x targets, row-major")
      .def_property_readonly(
          "weights", [](py::object self) { return view(self.cast<SynapseMatrix&>().weights(), self); },
          "Every synapse's weight in storage order, a writeable view")
      .def_property_readonly(
          "target_ids", [](py::object self) { return view(self.cast<const SynapseMatrix&>().target_ids(), self); },
          "Every synapse's target in storage order, a read-only view")
      .def_property_readonly(
          "delays", [](py::object self) { return view(self.cast<const SynapseMatrix&>().delays(), self); },
          "Every synapse's delay in steps in storage order, a read-only view")
      .def("source_ids", &source_ids, "Every synapse's source in storage order, a copy")
      .def("to_dense", &dense_copy, "The weights as a new sources x targets array (absent synapses read 0)")
      .def("set_dense", &set_dense, py::arg("weights"), "Sets every synapse's weight from a sources x targets array")
      .def(
          "incoming_sum",
          [](const SynapseMatrix& matrix, Index target) {
            if (target >= matrix.targets())
              fail_parameter("incoming_sum: target {} out of range, expected < {}", target, matrix.targets());
            return incoming_sum(matrix, target);
          },
          py::arg("target"), "The sum of one target's incoming weights");

  py::class_<ProjectionBase>(m, "Projection", "Synapses from one population into one input port of another")
      .def_property_readonly("source", &ProjectionBase::source, py::return_value_policy::reference_internal)
      .def_property_readonly("target", &ProjectionBase::target, py::return_value_policy::reference_internal)
      .def_property_readonly("port", &ProjectionBase::port)
      .def_property_readonly("max_delay_steps", &ProjectionBase::max_delay_steps)
      .def_property_readonly("synapse_count", &ProjectionBase::synapse_count)
      .def_property_readonly("events", &ProjectionBase::events, "Synaptic events delivered so far")
      .def("__repr__", [](const ProjectionBase& p) {
        return fmt::format("<neuroshard.Projection {} -> {}.{}: {} synapses>", p.source().name(), p.target().name(),
                           p.port(), p.synapse_count());
      });
  bind_matrix_projection<MatrixProjection<>>(m, "MatrixProjection",
                                             "A projection over a synapse matrix, static weights");
  bind_matrix_projection<MatrixProjection<TraceStdp>>(
      m, "TraceStdpProjection", "A projection over a synapse matrix, weights learned by trace STDP");

  m.def(
      "normalise_incoming",
      [](SynapseMatrix& matrix, double total) {
        py::gil_scoped_release unlocked;
        normalise_incoming(matrix, total);
      },
      py::arg("matrix"), py::arg("total"), "Scales every target's incoming weights so that they sum to `total`");
  m.def(
      "incoming_sum",
      [](const SynapseMatrix& matrix, Index target) {
        if (target >= matrix.targets())
          fail_parameter("incoming_sum: target {} out of range, expected < {}", target, matrix.targets());
        return incoming_sum(matrix, target);
      },
      py::arg("matrix"), py::arg("target"), "The sum of one target's incoming weights");
}

}  // namespace neuroshard::python
