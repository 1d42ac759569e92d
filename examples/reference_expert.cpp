// One reference expert (784 Poisson inputs -> 400 excitatory <-> 400 inhibitory) shown one real
// Nordland image for 350 ms + 150 ms rest with STDP on. Usage: reference_expert IMAGE.png
// The network is the place-recognition expert's spec (ensemble::expert_spec) with random
// initial weights and delays; the spec is data, printed before the partition built from it runs.
#include <neuroshard/ensemble/expert_spec.hpp>
#include <neuroshard/models/all.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <iostream>
using namespace neuroshard;
using namespace neuroshard::models;

int main(int argc, char** argv) {
  cv::Mat image = cv::imread(argc > 1 ? argv[1] : "../shared/data/nordland/summer/images-05000.png", cv::IMREAD_GRAYSCALE);
  if (image.empty()) return std::cerr << "cannot read the image\n", 1;
  cv::resize(image, image, {28, 28}, 0, 0, cv::INTER_LINEAR);
  std::vector<float> rates(image.begin<std::uint8_t>(), image.end<std::uint8_t>());
  for (float& r : rates) r /= 4.f;                                  // rate = pixel / 4 Hz

  Eigen::MatrixXf w = 0.3f * (Eigen::MatrixXf::Random(784, 400).array() * 0.5f + 0.51f);
  Eigen::MatrixXf delays = 5.f * (Eigen::MatrixXf::Random(784, 400).array() + 1.f);   // [0, 10) ms
  const NetworkSpec spec = ensemble::expert_spec(ensemble::ExpertShape{}, {.dt_ms = 0.1, .seed = 1}, Dense{w, delays});
  for (const auto& p : spec.populations) std::cout << p.name << ": " << p.size << " " << p.model.name() << "\n";
  for (const auto& j : spec.projections)
    std::cout << j.source << " -> " << j.target << " (" << j.port << "): " << j.wiring.name()
              << (j.wiring.plastic() ? ", plastic" : "") << "\n";

  Partition expert(spec);
  auto [input, exc, inh, plastic, counts, first_spikes] = ensemble::expert_parts(expert);
  expert.set_learning(true);
  normalise_incoming(plastic.matrix(), 78.0);
  input.state().set_rates(rates);
  expert.run(350);
  input.state().set_all(0.f);
  expert.run(150);
  std::cout << "excitatory spikes: " << counts.total() << ", synaptic events: " << expert.synaptic_events() << "\n";
  for (Index i = 0; i < 400; ++i)
    if (counts.counts()[i] > 0) std::cout << "neuron " << i << ": " << counts.counts()[i] << "\n";
}
