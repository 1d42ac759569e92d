// Uses the installed headers and libraries: a relay network whose spike times are known in
// advance, a parallel run that must not depend on the thread count, and an Eigen matrix made
// inside the library and freed here. Exits non-zero, naming what differed, on any mismatch.
#include <neuroshard/ensemble/metrics.hpp>
#include <neuroshard/models/all.hpp>

#include <cstdio>
#include <vector>

using namespace neuroshard;
using namespace neuroshard::models;

namespace {

int failures = 0;

void expect(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "consumer: %s\n", what);
    ++failures;
  }
}

// Source i fires once; after the 1.5 ms synaptic delay its 200 nA jump lifts relay neuron i from
// -65 mV by 0.01 * 10 MOhm * 200 nA = 20 mV in one Euler step (dt / tau_m = 0.01), past -50 mV.
// So relay i fires exactly one step after the arrival: step = source step + 15 + 1. The synaptic
// current decays with tau_syn = 0.5 ms, so after the 2 ms refractory period it is spent: one spike.
void relay_fires_after_the_delay() {
  Partition net({.dt_ms = 0.1, .seed = 3});
  auto& source = net.add_population<SpikeListSource>("source", 2, {.spikes = {{1.0, 0}, {3.0, 1}}});
  auto& relay = net.add_population<LifCurr>("relay", 2, {.tau_syn_ms = 0.5});
  Eigen::MatrixXf weights = Eigen::MatrixXf::Identity(2, 2) * 200.f;
  net.connect(source, relay, "i_syn", Dense{weights, {}, 1.5});
  auto& raster = net.monitor_spikes(relay);
  net.run(10);
  const std::vector<SpikeEvent> expected{{26, 0}, {46, 1}};
  expect(raster.events() == expected, "relay spikes are not at steps 26 (neuron 0) and 46 (neuron 1)");
}

// Poisson-driven populations in four partitions, driven near threshold (mean input about
// 2000 Hz * 0.18 nA * 5 ms = 1.8 nA, 18 mV above rest): the spike counts with one thread and
// with two must be identical and non-zero, and differ between partitions (their own streams).
std::vector<std::uint64_t> poisson_counts(unsigned threads) {
  Simulator simulator(threads);
  std::vector<SpikeCountMonitor*> monitors;
  for (std::uint64_t key = 0; key < 4; ++key) {
    Partition& p = simulator.add_partition({.dt_ms = 0.1, .seed = 11, .key = key});
    auto& input = p.add_population<PoissonSource>("input", 50, {.initial_rate_hz = 40});
    auto& cells = p.add_population<LifCurr>("cells", 20);
    p.connect(input, cells, "i_syn", Dense{Eigen::MatrixXf::Constant(50, 20, 0.18f)});
    monitors.push_back(&p.monitor_spike_counts(cells));
  }
  simulator.run(200);
  std::vector<std::uint64_t> totals;
  for (auto* m : monitors) totals.push_back(m->total());
  return totals;
}

void partitions_do_not_depend_on_threads() {
  const auto one = poisson_counts(1), two = poisson_counts(2);
  expect(one == two, "spike counts differ between one and two threads");
  expect(one[0] > 0, "the Poisson-driven cells never fired");
  expect(one[0] != one[1], "partitions with different keys gave the same spike count");
}

// The matrix is allocated by the library and released here: both sides must agree on Eigen's
// allocator, whatever instruction set each was compiled for.
void eigen_matrix_crosses_the_library_boundary() {
  Eigen::MatrixXd scores(2, 3);
  scores << 1, 4, 2, 0, 3, 5;
  const Eigen::MatrixXd shifted = ensemble::sequence_scores(scores, 1);  // S - max(S)
  expect(shifted.rows() == 2 && shifted.cols() == 3, "sequence_scores changed the shape");
  expect(shifted(0, 1) == -1.0 && shifted(1, 2) == 0.0 && shifted(1, 0) == -5.0, "sequence_scores(S, 1) != S - max(S)");
}

}  // namespace

int main() {
  relay_fires_after_the_delay();
  partitions_do_not_depend_on_threads();
  eigen_matrix_crosses_the_library_boundary();
  if (failures == 0) std::puts("consumer: installed neuroshard works");
  return failures == 0 ? 0 : 1;
}
