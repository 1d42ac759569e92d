// The C++ side of the Python bindings' same-spikes test: a network with every shipped population
// model and every kind of connectivity, static and plastic, built and run from C++; it prints
// every spike and the learned weights, which test_same_spikes.py compares with the same network
// built and run from Python. Every input value is a multiple of a power of two, exact in float,
// so both sides start from the same bits. Usage: spike_reference SEED
#include <cstdio>
#include <cstdlib>
#include <neuroshard/models/all.hpp>
#include <vector>

using namespace neuroshard;
using namespace neuroshard::models;

int main(int argc, char** argv) {
  const std::uint64_t seed = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 1;
  Partition net({.dt_ms = 0.1, .seed = seed, .key = 3});
  auto& poisson = net.add_population<PoissonSource>("poisson", 48);
  SpikeListSource::Parameters listed;
  for (int k = 0; k < 60; ++k) listed.spikes.push_back({1.0 + 0.5 * k, static_cast<Index>(k % 10)});
  auto& list = net.add_population<SpikeListSource>("list", 10, listed);
  LifCondAdaptive::Parameters exc_parameters;
  exc_parameters.theta_plus_mv = 0.25;
  exc_parameters.v_init_mv = -65;
  auto& exc = net.add_population<LifCondAdaptive>("exc", 32, exc_parameters);
  auto& inh = net.add_population<LifCond>("inh", 32);
  LifCurr::Parameters curr_parameters;
  curr_parameters.v_thresh_mv = -60;
  auto& curr = net.add_population<LifCurr>("curr", 16, curr_parameters);

  Eigen::MatrixXf w(48, 32), delays(48, 32);
  for (int i = 0; i < 48; ++i)
    for (int j = 0; j < 32; ++j) {
      w(i, j) = float((i * 31 + j * 17) % 101) * 0.0078125f;  // k / 128
      delays(i, j) = float((i * 7 + j * 3) % 40) * 0.25f;     // 0 .. 9.75 ms
    }
  TraceStdp::Parameters stdp;
  stdp.nu_pre = 0.0078125;
  stdp.nu_post = 0.0625;
  auto& plastic = net.connect(poisson, exc, "ge", Dense{w, delays}, TraceStdp{stdp});

  Sparse sparse;
  sparse.row_offsets.push_back(0);
  for (Index s = 0; s < 10; ++s) {
    for (Index t = 0; t < 4; ++t) {
      sparse.targets.push_back((s * 3 + t * 5) % 32);
      sparse.weights.push_back(0.5f + 0.125f * float(t));
      sparse.delays_ms.push_back(0.5f * float(t));
    }
    sparse.row_offsets.push_back(static_cast<std::uint32_t>(sparse.targets.size()));
  }
  net.connect(list, exc, "ge", sparse);
  net.connect(exc, inh, "ge", OneToOne{10.5f});
  net.connect(inh, exc, "gi", AllToAllButSelf{17.0f, 0.5});
  Eigen::MatrixXf to_curr = Eigen::MatrixXf::Constant(48, 16, 0.25f);
  net.connect(poisson, curr, "i_syn", Dense{to_curr, {}, 1.0});

  const PopulationBase* spiking[] = {&poisson, &list, &exc, &inh, &curr};
  std::vector<SpikeRasterMonitor*> rasters;
  for (const PopulationBase* p : spiking) rasters.push_back(&net.monitor_spikes(*p));

  std::vector<float> rates(48);
  for (int i = 0; i < 48; ++i) rates[i] = 10.f + 5.f * float(i % 8);
  net.set_learning(true);
  normalise_incoming(plastic.matrix(), 12.0);
  poisson.state().set_rates(rates);
  net.run(200);
  poisson.state().set_all(0.f);
  net.run(50);
  net.set_learning(false);
  poisson.state().set_rates(rates);
  net.run(100);

  for (std::size_t p = 0; p < rasters.size(); ++p)
    for (const SpikeEvent& e : rasters[p]->events())
      std::printf("raster %s %lld %u\n", spiking[p]->name().c_str(), static_cast<long long>(e.step), e.neuron);
  const SynapseMatrix& m = plastic.matrix();
  for (Index s = 0; s < m.sources(); ++s)
    for (std::uint32_t k = m.row_begin(s); k < m.row_end(s); ++k)
      std::printf("weight %u %u %.9g\n", s, m.target(k), static_cast<double>(m.weights()[k]));
  std::printf("events %llu\n", static_cast<unsigned long long>(net.synaptic_events()));
}
