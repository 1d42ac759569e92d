// Prints a fingerprint of everything one reference expert computes over a fixed schedule of
// presentations: every spike of every population, the final weights, the plasticity traces,
// theta and the whole neuron state, hashed bit for bit. Two builds of the engine that print the
// same lines compute the same numbers; an optimisation of the engine must not change a single line.
//
// The schedule trains, tests, and also switches learning on and off in the middle of an image,
// while spikes are in flight; a second expert (another seed, the depressing pre-synaptic term)
// trains and tests once more. Usage: expert_fingerprint [--ieee] [--per-source] [training presentations = 4]
// (--per-source: the named variant with one input delay per input, delivered as whole rows).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <string_view>
#include <vector>

#include "reference_expert_network.hpp"

namespace {

using namespace neuroshard;

// FNV-1a over the bytes of values without padding: the exact bit pattern of floats counts, not
// their value.
class Fingerprint {
 public:
  template <class T>
  void add(std::span<const T> values) {
    static_assert(std::has_unique_object_representations_v<T> || std::is_floating_point_v<T>,
                  "hash only types without padding bytes");
    const auto* bytes = reinterpret_cast<const unsigned char*>(values.data());
    for (std::size_t i = 0; i < values.size_bytes(); ++i) hash_ = (hash_ ^ bytes[i]) * 0x100000001b3ull;
  }
  template <class T>
  void add(const T& value) {
    add(std::span<const T>(&value, 1));
  }
  std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ull;
};

template <class T>
unsigned long long hash_of(std::span<const T> values) {
  Fingerprint f;
  f.add(values);
  return f.value();
}
template <class T, class Allocator>
unsigned long long hash_of(const std::vector<T, Allocator>& values) {
  return hash_of(std::span<const T>(values));
}

// Field by field: SpikeEvent has padding after the neuron id, whose bytes are undefined.
unsigned long long raster_hash(const SpikeRasterMonitor& raster) {
  Fingerprint f;
  for (const SpikeEvent& e : raster.events()) {
    f.add(e.step);
    f.add(e.neuron);
  }
  return f.value();
}

struct Observed {
  bench::ReferenceExpert& expert;
  SpikeRasterMonitor& input = expert.partition.monitor_spikes(expert.input);
  SpikeRasterMonitor& exc = expert.partition.monitor_spikes(expert.exc);
  SpikeRasterMonitor& inh = expert.partition.monitor_spikes(expert.inh);

  void report_spikes(const char* what) const {
    std::printf("%-22s input %016llx exc %016llx (%zu spikes) inh %016llx, events", what, raster_hash(input),
                raster_hash(exc), exc.events().size(), raster_hash(inh));
    for (const auto& projection : expert.partition.projections())
      std::printf(" %llu", (unsigned long long)projection->events());
    std::printf("\n");
  }

  void report_state(const char* when) const {
    const auto& plastic = expert.plastic;
    const auto& rule = plastic.rule();
    const Step now = expert.partition.now();
    std::vector<double> pre, post1, post2, theta;
    for (std::uint32_t k = 0; k < plastic.matrix().size(); ++k) pre.push_back(rule.pre_trace(plastic.matrix(), k, now));
    for (Index j = 0; j < plastic.matrix().targets(); ++j) {
      post1.push_back(rule.post1_trace(j, now));
      post2.push_back(rule.post2_trace(j, now));
    }
    const auto& e = expert.exc.state();
    const auto& i = expert.inh.state();
    for (Index n = 0; n < expert.exc.size(); ++n) theta.push_back(e.theta(n));
    std::printf("%-10s weights %016llx pre %016llx post1 %016llx post2 %016llx\n", when,
                hash_of(plastic.matrix().weights()), hash_of(pre), hash_of(post1), hash_of(post2));
    std::printf("%-10s theta %016llx scaled %016llx gain %016llx since %016llx refractory %016llx\n", when,
                hash_of(theta), hash_of(e.theta_scaled), hash_of(std::span<const double>(&e.theta_gain, 1)),
                hash_of(e.since_spike), hash_of(e.refractory_left));
    std::printf("%-10s exc v %016llx ge %016llx gi %016llx, inh v %016llx ge %016llx gi %016llx refractory %016llx\n",
                when, hash_of(e.v), hash_of(e.ge), hash_of(e.gi), hash_of(i.v), hash_of(i.ge), hash_of(i.gi),
                hash_of(i.refractory_left));
  }
};

}  // namespace

int main(int argc, char** argv) {
  // --ieee: subnormal floats kept (PartitionConfig::flush_subnormals off). The lines of spikes,
  // weights, traces, theta and v must be those of the default run; only the conductances' may
  // differ, in their subnormal tails.
  bool ieee = false, per_source = false;
  for (; argc > 1 && std::string_view(argv[1]).starts_with("--"); --argc, ++argv) {
    const std::string_view flag = argv[1];
    if (flag == "--ieee") {
      ieee = true;
    } else if (flag == "--per-source") {
      per_source = true;
    } else {
      std::fprintf(stderr, "expert_fingerprint: unknown option %s (expected --ieee or --per-source)\n", argv[1]);
      return 2;
    }
  }
  const int training = argc > 1 ? std::atoi(argv[1]) : 4;
  const auto summer = bench::nordland_rates("images-05000.png");
  const auto other = bench::nordland_rates("images-05100.png");

  bench::ReferenceExpert expert({.per_source_delays = per_source, .flush_subnormals = !ieee});
  Observed observed{expert};
  for (int i = 0; i < training; ++i) expert.present(i % 2 ? other : summer, true);
  observed.report_spikes("training");
  observed.report_state("trained");
  expert.present(summer, false);
  expert.present(other, false);
  observed.report_spikes("test");
  observed.report_state("tested");

  // Learning switched while the image is on: spikes are in flight at every switch.
  expert.partition.set_learning(true);
  expert.input.state().set_rates(other);
  expert.partition.run(120.05);
  expert.partition.set_learning(false);
  expert.partition.run(80.03);
  expert.partition.set_learning(true);
  expert.partition.run(3.3);
  expert.partition.set_learning(false);
  expert.partition.run(0.1);
  expert.partition.set_learning(true);
  expert.partition.run(60);
  observed.report_state("mid image");
  expert.input.state().set_all(0.f);
  expert.partition.run(4);
  expert.partition.set_learning(false);
  expert.partition.run(146);
  observed.report_spikes("switching in flight");
  observed.report_state("end");

  // Another seed and the original (depressing) pre-synaptic term of Diehl & Cook.
  bench::ReferenceExpert depressing(
      {.seed = 2, .stdp = {.pre_sign = models::PreTermSign::Depress}, .per_source_delays = per_source,
       .flush_subnormals = !ieee});
  Observed observed_depressing{depressing};
  depressing.present(other, true);
  depressing.present(summer, true);
  depressing.present(other, false);
  observed_depressing.report_spikes("depressing");
  observed_depressing.report_state("depressing");

  std::printf("synaptic events %llu + %llu\n", (unsigned long long)expert.partition.synaptic_events(),
              (unsigned long long)depressing.partition.synaptic_events());
}
