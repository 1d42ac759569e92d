// The bit-accurate emulator against the float engine on the same expert (784 -> 400 -> 400, the
// weights of a synthetic expert built from 25 Nordland images) and the same input (Poisson spikes
// at pixel / 4 Hz of one Nordland image, same seed): one test presentation per iteration, 350 ms
// image + 150 ms rest, no plasticity. The goal: the fixed-point expert costs at most twice the
// float expert at the same step.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "neuroshard/core/partition.hpp"
#include "neuroshard/ensemble/expert_spec.hpp"
#include "neuroshard/hw/expert_forms.hpp"
#include "neuroshard/hw/quantiser.hpp"
#include "neuroshard/models/poisson_source.hpp"

#include "../test/support/hw_forms.hpp"  // a synthetic expert as a spec

namespace {

using namespace neuroshard;

std::vector<float> grey_28x28(std::size_t place) {
  char name[64];
  std::snprintf(name, sizeof name, "/nordland/summer/images-%05zu.png", place);
  cv::Mat image = cv::imread(std::string(NEUROSHARD_SHARED_DATA) + name, cv::IMREAD_GRAYSCALE);
  if (image.empty()) throw std::runtime_error(std::string("cannot read ") + NEUROSHARD_SHARED_DATA + name);
  cv::resize(image, image, {28, 28}, 0, 0, cv::INTER_LINEAR);
  return {image.begin<std::uint8_t>(), image.end<std::uint8_t>()};
}

// Every form of one expert, built once.
const hw::ExpertForms& expert() {
  static const hw::ExpertForms forms = [] {
    std::vector<std::vector<float>> prototypes;
    for (std::size_t k = 0; k < 25; ++k) {
      prototypes.push_back(grey_28x28(5000 + 10 * k));
      for (float& v : prototypes.back()) v /= 255.f;
    }
    // The expert's shape (its spec with no weights yet), trained by synthetic prototypes.
    const hw::ExpertNetwork shape = hw::expert_network(ensemble::expert_spec(
        {}, {}, models::Dense{Eigen::MatrixXf::Zero(784, 400)}, {}, ensemble::ExpertDrive::Spikes, false));
    const hw::ExpertNetwork trained = hw::synthetic_expert(shape, prototypes);
    return hw::expert_forms({"synthetic", test_support::hw_expert_spec(trained)}, hw::builtin_profile("loihi2"));
  }();
  return forms;
}

// One form at the step asked for (the float engine runs at any), with Poisson input.
NetworkSpec presented(hw::Backend backend, double dt_ms, const hw::ExpertForms& forms) {
  NetworkSpec spec = forms.spec(backend);
  spec.partition = {.dt_ms = dt_ms, .seed = 7};
  spec.population("input").model = ModelSpec::of<models::PoissonSource>();
  spec.monitors.clear();
  return spec;
}

struct Presenter {
  Partition partition;
  Population<models::PoissonSource>& input;
  SpikeCountMonitor& counts;
  std::vector<float> rates;

  Presenter(hw::Backend backend, double dt_ms, const hw::ExpertForms& forms)
      : partition(presented(backend, dt_ms, forms)),
        input(partition.population_as<models::PoissonSource>("input")),
        counts(partition.monitor_spike_counts(partition.population("exc"))),
        rates(grey_28x28(5000)) {
    for (float& r : rates) r /= 4.f;
  }

  void present() {
    input.state().set_rates(rates);
    partition.run(350);
    input.state().set_all(0.f);
    partition.run(150);
  }
};

void run(benchmark::State& state, hw::Backend backend, double dt_ms) {
  Presenter p(backend, dt_ms, expert());
  for (int warm = 0; warm < 2; ++warm) p.present();
  const std::uint64_t events0 = p.partition.synaptic_events();
  const Step step0 = p.partition.now();
  std::uint64_t spikes = 0;
  for (auto _ : state) {
    p.counts.restart();
    p.present();
    spikes += p.counts.total();
  }
  const double n = double(state.iterations());
  const double steps = double(p.partition.now() - step0);
  state.counters["dt_ms"] = dt_ms;
  state.counters["exc_spikes"] = double(spikes) / n;
  state.counters["events_per_presentation"] = double(p.partition.synaptic_events() - events0) / n;
  state.counters["ns_per_step"] = benchmark::Counter(steps * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_FloatConductanceExpert(benchmark::State& state) { run(state, hw::Backend::FloatConductance, 0.1); }
void BM_FloatConductanceExpertAtHwStep(benchmark::State& state) {
  run(state, hw::Backend::FloatConductance, expert().dt_ms(hw::Backend::FloatCurrent));
}
void BM_FloatCurrentExpert(benchmark::State& state) {
  run(state, hw::Backend::FloatCurrent, expert().dt_ms(hw::Backend::FloatCurrent));
}
void BM_FixedExpert(benchmark::State& state) {
  run(state, hw::Backend::FixedCurrent, expert().dt_ms(hw::Backend::FixedCurrent));
}
void BM_FixedConductanceExpert(benchmark::State& state) {
  run(state, hw::Backend::FixedConductance, expert().dt_ms(hw::Backend::FixedConductance));
}

BENCHMARK(BM_FloatConductanceExpert)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_FloatConductanceExpertAtHwStep)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_FloatCurrentExpert)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_FixedExpert)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_FixedConductanceExpert)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
