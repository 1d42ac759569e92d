// The C++ side of the Python bindings' speed comparison (presentation_speed.py): the reference
// expert of examples/reference_expert.cpp shown images as training presentations (normalise the
// input weights, 350 ms of image, 150 ms of rest, STDP on), timed one by one. The Python side
// runs the same network with the same weights and seed, so both do the same work spike for spike.
// Usage: presentation_speed IMAGE.png...   Prints "presentation <seconds> <excitatory spikes>".
#include <chrono>
#include <cstdio>
#include <neuroshard/models/all.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

using namespace neuroshard;
using namespace neuroshard::models;

int main(int argc, char** argv) {
  std::vector<std::vector<float>> images;
  for (int a = 1; a < argc; ++a) {
    cv::Mat image = cv::imread(argv[a], cv::IMREAD_GRAYSCALE);
    if (image.empty()) return std::fprintf(stderr, "cannot read %s\n", argv[a]), 1;
    cv::resize(image, image, {28, 28}, 0, 0, cv::INTER_LINEAR);
    std::vector<float> rates(image.begin<std::uint8_t>(), image.end<std::uint8_t>());
    for (float& r : rates) r /= 4.f;
    images.push_back(std::move(rates));
  }

  Partition expert({.dt_ms = 0.1, .seed = 1});
  auto& input = expert.add_population<PoissonSource>("input", 784);
  auto& exc = expert.add_population<LifCondAdaptive>("exc", 400);
  auto& inh = expert.add_population<LifCond>("inh", 400);
  Eigen::MatrixXf w = 0.3f * (Eigen::MatrixXf::Random(784, 400).array() * 0.5f + 0.51f);
  Eigen::MatrixXf delays = 5.f * (Eigen::MatrixXf::Random(784, 400).array() + 1.f);
  auto& plastic = expert.connect(input, exc, "ge", Dense{w, delays}, TraceStdp{});
  expert.connect(exc, inh, "ge", OneToOne{10.4f});
  expert.connect(inh, exc, "gi", AllToAllButSelf{17.0f});
  auto& counts = expert.monitor_spike_counts(exc);
  expert.set_learning(true);

  for (const auto& rates : images) {
    const auto start = std::chrono::steady_clock::now();
    counts.restart();
    normalise_incoming(plastic.matrix(), 78.0);
    input.state().set_rates(rates);
    expert.run(350);
    input.state().set_all(0.f);
    expert.run(150);
    const std::uint64_t spikes = counts.total();
    const std::chrono::duration<double> seconds = std::chrono::steady_clock::now() - start;
    std::printf("presentation %.6f %llu\n", seconds.count(), static_cast<unsigned long long>(spikes));
  }
}
