#include "neuroshard/models/expected_drive.hpp"

#include "neuroshard/models/input_rates.hpp"

#include <algorithm>

namespace neuroshard::models {

void RateSource::State::set_rates(std::span<const float> rates) {
  assign_rates(rate_hz, rates, "rate_source");
  ++version;
}

void RateSource::State::set_all(float rate) {
  assign_all_rates(rate_hz, rate, "rate_source");
  ++version;
}

namespace {

class ExpectedDriveProjection final : public ProjectionBase {
 public:
  bool drives_without_spikes() const override { return true; }
  ExpectedDriveProjection(const ProjectionSite& site, Population<RateSource>& source, const Eigen::MatrixXf& weights)
      : ProjectionBase(site.source, site.target, site.port),
        rates_(source.state()),
        weights_(weights),
        dt_s_(static_cast<float>(site.time.dt_ms() * 1e-3)),
        drive_(Eigen::VectorXf::Zero(weights.cols())) {}

  Step max_delay_steps() const override { return 0; }
  std::size_t synapse_count() const override { return static_cast<std::size_t>(weights_.size()); }

  void deliver_pre(const StepContext&) override {
    if (seen_version_ != rates_.version) {
      const Eigen::Map<const Eigen::VectorXf> rates(rates_.rate_hz.data(), Eigen::Index(rates_.rate_hz.size()));
      drive_.noalias() = weights_.transpose() * rates;
      drive_ *= dt_s_;
      silent_ = (drive_.array() == 0.f).all();
      seen_version_ = rates_.version;
    }
    if (silent_) return;
    const auto n = static_cast<std::size_t>(drive_.size());
    const float* __restrict d = drive_.data();
    float* __restrict port = port_;
    for (std::size_t j = 0; j < n; ++j) port[j] += d[j];
  }

 private:
  const RateSource::State& rates_;
  Eigen::MatrixXf weights_;
  float dt_s_;
  Eigen::VectorXf drive_;  // per target: conductance added per step
  std::uint64_t seen_version_ = ~std::uint64_t{0};
  bool silent_ = true;
};

}  // namespace

std::unique_ptr<ProjectionBase> ExpectedDrive::build(const ProjectionSite& site) const {
  auto* source = dynamic_cast<Population<RateSource>*>(&site.source);
  if (!source)
    fail_parameter("expected drive {} -> {}: the source must be a rate_source population, got {}", site.source.name(),
                   site.target.name(), site.source.model_name());
  if (weights.rows() != Eigen::Index(site.source.size()) || weights.cols() != Eigen::Index(site.target.size()))
    fail_parameter("expected drive {} -> {}: weights are {}x{}, expected {}x{} (source size x target size)",
                   site.source.name(), site.target.name(), weights.rows(), weights.cols(), site.source.size(),
                   site.target.size());
  return std::make_unique<ExpectedDriveProjection>(site, *source, weights);
}

}  // namespace neuroshard::models
