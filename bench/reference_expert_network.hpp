#pragma once
// The reference expert as benchmarks build it: real image rates, reference constants.
#include <neuroshard/ensemble/expert_spec.hpp>
#include <neuroshard/models/all.hpp>
#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <string>

namespace neuroshard::bench {

// Rates (pixel / 4 Hz) of a Nordland frame, grey and resized to 28x28 (no patch normalisation:
// the benchmark needs a realistic spike load, not place-recognition accuracy).
inline std::vector<float> nordland_rates(const std::string& name = "images-05000.png") {
  const std::string path = std::string(NEUROSHARD_SHARED_DATA) + "/nordland/summer/" + name;
  cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
  if (image.empty()) throw Error("cannot read benchmark image " + path);
  cv::resize(image, image, {28, 28}, 0, 0, cv::INTER_LINEAR);
  cv::cvtColor(image, image, cv::COLOR_BGR2GRAY);
  std::vector<float> rates;
  for (int i = 0; i < 784; ++i) rates.push_back(image.data[i] / 4.f);
  return rates;
}

// The 25 frames of one training block: every tenth summer frame from images-00210 on.
inline std::vector<std::vector<float>> block_rates() {
  std::vector<std::vector<float>> block;
  for (int i = 0; i < 25; ++i) block.push_back(nordland_rates(fmt::format("images-{:05d}.png", 210 + 10 * i)));
  return block;
}

struct ReferenceExpertOptions {
  std::uint64_t seed = 1;
  models::TraceStdp::Parameters stdp{};
  // Input delays: the reference draws one per synapse; per_source_delays draws one per input
  // (every synapse of an input shares it), which the engine delivers as whole rows.
  bool per_source_delays = false;
  // As the place-recognition experts run (PartitionConfig::flush_subnormals).
  bool flush_subnormals = true;
  double dt_ms = 0.1;
  // The rest after each image advanced in closed form once the network is quiet
  // (Partition::run_relaxed, variants.rest_integration = "closed-form").
  bool closed_form_rest = false;
};

struct ReferenceExpert {
  bool closed_form_rest;
  Partition partition;
  ensemble::ExpertParts parts;
  Population<models::PoissonSource>& input;
  Population<models::LifCondAdaptive>& exc;
  Population<models::LifCond>& inh;
  MatrixProjection<models::TraceStdp>& plastic;
  SpikeCountMonitor& counts;

  explicit ReferenceExpert(const ReferenceExpertOptions& o = {})
      : closed_form_rest(o.closed_form_rest),
        partition(ensemble::expert_spec(ensemble::ExpertShape{.stdp = o.stdp},
                                        {.dt_ms = o.dt_ms, .seed = o.seed, .flush_subnormals = o.flush_subnormals},
                                        dense_input(o.seed, o.per_source_delays))),
        parts(ensemble::expert_parts(partition)),
        input(parts.input),
        exc(parts.exc),
        inh(parts.inh),
        plastic(parts.plastic),
        counts(parts.counts) {}

  static models::Dense dense_input(std::uint64_t seed, bool per_source_delays) {
    RandomStream rng(seed, {7});
    Eigen::MatrixXf w(784, 400), d(784, 400);
    for (Eigen::Index i = 0; i < w.size(); ++i) w(i) = float(0.3 * (rng.uniform() + 0.01));
    if (per_source_delays)
      for (Eigen::Index i = 0; i < d.rows(); ++i) d.row(i).setConstant(float(10.0 * rng.uniform()));
    else
      for (Eigen::Index i = 0; i < d.size(); ++i) d(i) = float(10.0 * rng.uniform());
    return {w, d};
  }

  // One presentation: normalise (when learning), 350 ms of image, 150 ms of rest.
  void present(const std::vector<float>& rates, bool learning) {
    partition.set_learning(learning);
    if (learning) models::normalise_incoming(plastic.matrix(), 78.0);
    input.state().set_rates(rates);
    partition.run(350);
    input.state().set_all(0.f);
    if (closed_form_rest) {
      relaxed_steps_ += partition.run_relaxed(150);
      ++rests_;
    } else {
      partition.run(150);
    }
  }

  // Closed-form rests: the mean number of a rest's steps advanced in closed form.
  double rest_steps_relaxed() const { return rests_ == 0 ? 0.0 : static_cast<double>(relaxed_steps_) / rests_; }

 private:
  Step relaxed_steps_ = 0;
  int rests_ = 0;
};

}  // namespace neuroshard::bench
