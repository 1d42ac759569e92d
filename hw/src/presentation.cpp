#include "neuroshard/hw/presentation.hpp"

#include <optional>

namespace neuroshard::hw {

namespace {

// The operation counter of one presentation run, per presentation.
class CountingObserver : public models::PresentationObserver {
 public:
  CountingObserver(const OperationCounting& counting, std::vector<ActivityRecord>& activity)
      : counting_(counting), activity_(activity) {}
  void built(Partition& partition) override {
    counter_.emplace(partition, counting_.graph, counting_.allocation, counting_.partition_index, counting_.profile);
  }
  void stepped() override { counter_->record(); }
  void presentation_started() override { counter_->restart(); }
  void presentation_ended() override { activity_.push_back(counter_->activity()); }

 private:
  const OperationCounting& counting_;
  std::vector<ActivityRecord>& activity_;
  std::optional<OperationCounter> counter_;
};

}  // namespace

PresentationRun run_presentations(const NetworkSpec& form, std::span<const models::SpikeListSource::Spike> spikes,
                                  std::size_t presentations, const PresentationSchedule& schedule,
                                  const OperationCounting* counting) {
  PresentationRun run;
  std::optional<CountingObserver> observer;
  if (counting) observer.emplace(*counting, run.activity);
  run.excitatory_counts = models::presentation_counts(form, spikes, presentations, schedule, "input", "exc",
                                                    observer ? &*observer : nullptr);
  return run;
}

}  // namespace neuroshard::hw
