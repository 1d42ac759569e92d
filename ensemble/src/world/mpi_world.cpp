// The world of a build with MPI: the processes an MPI launcher started, through the MPI C API.
// Only the main thread calls MPI (MPI_THREAD_FUNNELED); worker threads never do. MPI's default
// error handler stays in place: a failed MPI call ends the whole run rather than leaving ranks
// waiting for each other. A rank that reaches a collective operation early (its experts done
// before the others') waits asleep, not in MPI's busy polling, which would take the CPU from
// ranks still working on the same cores.
#include <mpi.h>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <cstdlib>
#include <numeric>
#include <thread>

#include "neuroshard/core/error.hpp"
#include "neuroshard/ensemble/communicator.hpp"

namespace neuroshard::ensemble {
namespace {

int message_size(std::string_view bytes) {
  if (bytes.size() > static_cast<std::size_t>(INT_MAX))
    throw Error(fmt::format("a message of {} bytes between processes exceeds the MPI limit of {} bytes", bytes.size(),
                            INT_MAX));
  return static_cast<int>(bytes.size());
}

// Where each rank's part starts in the concatenation of all parts.
std::vector<int> offsets_of(const std::vector<int>& sizes) {
  std::vector<int> offsets(sizes.size(), 0);
  long long total = 0;
  for (std::size_t r = 0; r < sizes.size(); ++r) {
    offsets[r] = static_cast<int>(total);
    total += sizes[r];
  }
  if (total > INT_MAX) throw Error(fmt::format("{} bytes gathered from the processes exceed the MPI limit", total));
  return offsets;
}

std::vector<std::string> split(const std::string& all, const std::vector<int>& sizes, const std::vector<int>& offsets) {
  std::vector<std::string> parts;
  for (std::size_t r = 0; r < sizes.size(); ++r) parts.push_back(all.substr(offsets[r], sizes[r]));
  return parts;
}

// MPI calls a reduction's operator through a plain function; the merge it stands for is set
// just before each reduction (only the main thread calls MPI).
Communicator::RecordMerge active_merge = nullptr;
void merge_records(void* from, void* into, int* count, MPI_Datatype*) {
  active_merge(static_cast<const char*>(from), static_cast<char*>(into), static_cast<std::size_t>(*count));
}

// Returns once every rank has called it, sleeping (at most a few milliseconds at a time) until then.
void arrive_all() {
  MPI_Request request;
  MPI_Ibarrier(MPI_COMM_WORLD, &request);
  auto pause = std::chrono::microseconds(50);
  for (int done = 0;;) {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) return;
    std::this_thread::sleep_for(pause);
    pause = std::min(2 * pause, std::chrono::microseconds(5000));
  }
}

class MpiCommunicator final : public Communicator {
 public:
  MpiCommunicator() {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiCommunicator() override { MPI_Finalize(); }
  MpiCommunicator(const MpiCommunicator&) = delete;
  MpiCommunicator& operator=(const MpiCommunicator&) = delete;

  int rank() const override { return rank_; }
  int size() const override { return size_; }

  std::vector<std::string> gather(std::string_view bytes) const override {
    arrive_all();
    int size = message_size(bytes);
    std::vector<int> sizes(rank_ == 0 ? static_cast<std::size_t>(size_) : 0);
    MPI_Gather(&size, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    std::vector<int> offsets;
    std::string all;
    if (rank_ == 0) {
      offsets = offsets_of(sizes);
      all.resize(static_cast<std::size_t>(offsets.back()) + static_cast<std::size_t>(sizes.back()));
    }
    MPI_Gatherv(bytes.data(), size, MPI_BYTE, all.data(), sizes.data(), offsets.data(), MPI_BYTE, 0, MPI_COMM_WORLD);
    return rank_ == 0 ? split(all, sizes, offsets) : std::vector<std::string>{};
  }

  std::vector<std::string> all_gather(std::string_view bytes) const override {
    arrive_all();
    int size = message_size(bytes);
    std::vector<int> sizes(static_cast<std::size_t>(size_));
    MPI_Allgather(&size, 1, MPI_INT, sizes.data(), 1, MPI_INT, MPI_COMM_WORLD);
    const std::vector<int> offsets = offsets_of(sizes);
    std::string all(static_cast<std::size_t>(offsets.back()) + static_cast<std::size_t>(sizes.back()), '\0');
    MPI_Allgatherv(bytes.data(), size, MPI_BYTE, all.data(), sizes.data(), offsets.data(), MPI_BYTE, MPI_COMM_WORLD);
    return split(all, sizes, offsets);
  }

  std::string reduce(std::string_view records, std::size_t record_bytes, RecordMerge merge) const override {
    arrive_all();
    if (record_bytes == 0 || records.size() % record_bytes != 0 || record_bytes > static_cast<std::size_t>(INT_MAX))
      throw Error(fmt::format("a reduction of {} bytes in records of {} bytes", records.size(), record_bytes));
    const int count = message_size(records) / static_cast<int>(record_bytes);
    MPI_Datatype record;
    MPI_Type_contiguous(static_cast<int>(record_bytes), MPI_BYTE, &record);
    MPI_Type_commit(&record);
    MPI_Op op;
    MPI_Op_create(&merge_records, 1, &op);
    active_merge = merge;
    std::string merged(rank_ == 0 ? records.size() : 0, '\0');
    MPI_Reduce(records.data(), merged.data(), count, record, op, 0, MPI_COMM_WORLD);
    MPI_Op_free(&op);
    MPI_Type_free(&record);
    return merged;
  }

  std::string shift_down(std::string_view bytes) const override {
    const int below = rank_ > 0 ? rank_ - 1 : MPI_PROC_NULL;
    const int above = rank_ + 1 < size_ ? rank_ + 1 : MPI_PROC_NULL;
    return send_receive(bytes, below, above);
  }

  std::string shift_up(std::string_view bytes) const override {
    const int below = rank_ > 0 ? rank_ - 1 : MPI_PROC_NULL;
    const int above = rank_ + 1 < size_ ? rank_ + 1 : MPI_PROC_NULL;
    return send_receive(bytes, above, below);
  }

  std::string broadcast(std::string_view bytes) const override {
    arrive_all();
    int size = rank_ == 0 ? message_size(bytes) : 0;
    MPI_Bcast(&size, 1, MPI_INT, 0, MPI_COMM_WORLD);
    std::string text = rank_ == 0 ? std::string(bytes) : std::string(static_cast<std::size_t>(size), '\0');
    MPI_Bcast(text.data(), size, MPI_BYTE, 0, MPI_COMM_WORLD);
    return text;
  }

  double max(double value) const override {
    arrive_all();
    double result = value;
    MPI_Allreduce(&value, &result, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    return result;
  }

  [[noreturn]] void abort(int status) const override {
    MPI_Abort(MPI_COMM_WORLD, status);
    std::_Exit(status);  // MPI_Abort does not return; this only satisfies [[noreturn]]
  }

 private:
  // Sends the bytes to rank `to` and returns those of rank `from` (either MPI_PROC_NULL: nothing
  // sent, nothing received): the exchange of the shifts.
  std::string send_receive(std::string_view bytes, int to, int from) const {
    arrive_all();
    int size = message_size(bytes), received = 0;
    MPI_Sendrecv(&size, 1, MPI_INT, to, 0, &received, 1, MPI_INT, from, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    std::string text(static_cast<std::size_t>(received), '\0');
    MPI_Sendrecv(bytes.data(), size, MPI_BYTE, to, 1, text.data(), received, MPI_BYTE, from, 1, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE);
    return text;
  }

  int rank_ = 0;
  int size_ = 1;
};

}  // namespace

bool built_with_mpi() { return true; }

std::unique_ptr<Communicator> open_world() {
  // MPI only for a launched job: a plain start stays free of MPI's run-time (and of its handlers).
  if (launched_processes() == 0) return std::make_unique<SerialCommunicator>();
  return std::make_unique<MpiCommunicator>();
}

}  // namespace neuroshard::ensemble
