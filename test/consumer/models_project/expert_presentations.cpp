// The reference expert of the place-recognition ensemble (784 Poisson inputs, 400 adaptive
// excitatory and 400 inhibitory neurons, trace STDP on input synapses with one delay per synapse)
// declared with the public API in a user's own program, trained and tested on a fixed synthetic
// image. It prints a fingerprint of every spike and of the learned weights, and the time of a
// presentation. Built both inside neuroshard (its own flags) and against the installed package
// with plain -O2: the fingerprints must be equal, and the times show what the user's flags cost.
//
// Usage: expert_presentations [timed training presentations = 10] [timed test presentations = 10]
#include <neuroshard/models/all.hpp>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <cstdlib>
#include <span>
#include <vector>

using namespace neuroshard;
using namespace neuroshard::models;

namespace {

// FNV-1a over the exact bytes of the values.
class Fingerprint {
 public:
  template <class T>
  void add(std::span<const T> values) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(values.data());
    for (std::size_t i = 0; i < values.size_bytes(); ++i) hash_ = (hash_ ^ bytes[i]) * 0x100000001b3ull;
  }
  template <class T>
  void add(const T& value) {
    add(std::span<const T>(&value, 1));
  }
  unsigned long long value() const { return hash_; }

 private:
  unsigned long long hash_ = 0xcbf29ce484222325ull;
};

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }
double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Expert {
  Partition partition{{.dt_ms = 0.1, .seed = 1, .flush_subnormals = true}};
  Population<PoissonSource>& input = partition.add_population<PoissonSource>("input", 784);
  Population<LifCondAdaptive>& exc = partition.add_population<LifCondAdaptive>("exc", 400);
  Population<LifCond>& inh = partition.add_population<LifCond>("inh", 400);
  MatrixProjection<TraceStdp>& plastic = partition.connect(input, exc, "ge", input_synapses(), TraceStdp{});
  SpikeRasterMonitor& exc_spikes = partition.monitor_spikes(exc);
  SpikeRasterMonitor& inh_spikes = partition.monitor_spikes(inh);

  Expert() {
    partition.connect(exc, inh, "ge", OneToOne{10.4f});
    partition.connect(inh, exc, "gi", AllToAllButSelf{17.0f});
  }

  // The reference's initial weights 0.3 (U + 0.01) and delays U[0, 10) ms, one per synapse.
  static Dense input_synapses() {
    RandomStream rng(1, {7});
    Eigen::MatrixXf w(784, 400), d(784, 400);
    for (Eigen::Index i = 0; i < w.size(); ++i) w(i) = static_cast<float>(0.3 * (rng.uniform() + 0.01));
    for (Eigen::Index i = 0; i < d.size(); ++i) d(i) = static_cast<float>(10.0 * rng.uniform());
    return {w, d};
  }

  // One presentation as the reference's: normalisation when learning, 350 ms image, 150 ms rest.
  void present(const std::vector<float>& rates, bool learning) {
    partition.set_learning(learning);
    if (learning) normalise_incoming(plastic.matrix(), 78.0);
    input.state().set_rates(rates);
    partition.run(350);
    input.state().set_all(0.f);
    partition.run(150);
  }
};

// A fixed image: rates of 0 .. 63.75 Hz (pixel / 4) in a pattern with the spread of a real frame.
std::vector<float> image_rates() {
  std::vector<float> rates(784);
  for (std::size_t i = 0; i < rates.size(); ++i) rates[i] = static_cast<float>((i * 97 + (i / 28) * 31) % 256) / 4.f;
  return rates;
}

struct Timing {
  double cpu_ms, wall_ms;
};

Timing timed(Expert& expert, const std::vector<float>& rates, bool learning, int presentations) {
  const double cpu0 = cpu_seconds(), wall0 = wall_seconds();
  for (int i = 0; i < presentations; ++i) expert.present(rates, learning);
  return {1e3 * (cpu_seconds() - cpu0) / presentations, 1e3 * (wall_seconds() - wall0) / presentations};
}

}  // namespace

int main(int argc, char** argv) {
  const int train = argc > 1 ? std::atoi(argv[1]) : 10, test = argc > 2 ? std::atoi(argv[2]) : 10;
  if (train < 1 || test < 1) {
    std::fprintf(stderr, "usage: expert_presentations [training presentations >= 1] [test presentations >= 1]\n");
    return 2;
  }
  const std::vector<float> rates = image_rates();
  Expert expert;
  for (int warm = 0; warm < 3; ++warm) expert.present(rates, true);  // past the synchronous first image
  const Timing training = timed(expert, rates, true, train);
  const Timing testing = timed(expert, rates, false, test);

  Fingerprint spikes, weights;
  for (const auto* raster : {&expert.exc_spikes, &expert.inh_spikes})
    for (const SpikeEvent& e : raster->events()) {
      spikes.add(e.step);
      spikes.add(e.neuron);
    }
  weights.add(std::span<const float>(expert.plastic.matrix().weights()));
  std::printf("fingerprint spikes %016llx weights %016llx (%zu excitatory spikes)\n", spikes.value(), weights.value(),
              expert.exc_spikes.events().size());
  std::printf("train_presentation_ms cpu %.3f wall %.3f\n", training.cpu_ms, training.wall_ms);
  std::printf("test_presentation_ms cpu %.3f wall %.3f\n", testing.cpu_ms, testing.wall_ms);
}
