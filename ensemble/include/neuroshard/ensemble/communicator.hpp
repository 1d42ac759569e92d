#pragma once
// The processes of one run and the few collective operations the pipeline needs between them.
// A run started by an MPI launcher (mpirun, srun) gets the MPI world; any other run, and every
// run of a build without MPI (NEUROSHARD_MPI=OFF), is one process alone (SerialCommunicator).
// Every operation is collective: every rank calls it, in the same order, from its main thread.
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace neuroshard::ensemble {

class Communicator {
 public:
  virtual ~Communicator() = default;

  virtual int rank() const = 0;
  virtual int size() const = 0;
  bool is_root() const { return rank() == 0; }

  // Every rank's bytes in rank order on rank 0; an empty list on the other ranks.
  virtual std::vector<std::string> gather(std::string_view bytes) const = 0;
  // Merges two arrays of `count` records each: into[i] becomes the merge of from[i] and into[i].
  using RecordMerge = void (*)(const char* from, char* into, std::size_t count);
  // Every rank's records (each `record_bytes` long, the same number on every rank) merged record
  // by record on rank 0, along a tree of the ranks: rank 0 holds one array at a time, however
  // many ranks there are. `merge` must be associative and commutative. Empty on the other ranks.
  virtual std::string reduce(std::string_view records, std::size_t record_bytes, RecordMerge merge) const = 0;
  // Every rank's bytes in rank order on every rank.
  virtual std::vector<std::string> all_gather(std::string_view bytes) const = 0;
  // Every rank r sends its bytes to rank r - 1 and returns those of rank r + 1 (nothing on the
  // last rank): the exchange of neighbours in rank order.
  virtual std::string shift_down(std::string_view bytes) const = 0;
  // Every rank r sends its bytes to rank r + 1 and returns those of rank r - 1 (nothing on rank
  // 0): the same exchange the other way.
  virtual std::string shift_up(std::string_view bytes) const = 0;
  // Rank 0's bytes on every rank (the argument of the other ranks is ignored).
  virtual std::string broadcast(std::string_view bytes) const = 0;
  // The largest of the ranks' values, on every rank.
  virtual double max(double value) const = 0;
  // Ends every process of the run with `status`. Used after a failure on one rank, which the
  // other ranks could otherwise wait for forever.
  [[noreturn]] virtual void abort(int status) const = 0;
};

// One process: the collective operations are identities.
class SerialCommunicator final : public Communicator {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  std::vector<std::string> gather(std::string_view bytes) const override { return {std::string(bytes)}; }
  std::vector<std::string> all_gather(std::string_view bytes) const override { return {std::string(bytes)}; }
  std::string reduce(std::string_view records, std::size_t, RecordMerge) const override { return std::string(records); }
  std::string shift_down(std::string_view) const override { return {}; }
  std::string shift_up(std::string_view) const override { return {}; }
  std::string broadcast(std::string_view bytes) const override { return std::string(bytes); }
  double max(double value) const override { return value; }
  [[noreturn]] void abort(int status) const override;
};

// The communicator of a single-process caller (the default of VprPipeline).
const Communicator& serial_communicator();

// The processes this program was started as: the MPI world when an MPI launcher started it
// (MPI is initialised here and finalised when the returned object goes), else one process.
// Throws Error when several processes were launched but the build has no MPI.
std::unique_ptr<Communicator> open_world();

// Whether this build can run as several processes.
bool built_with_mpi();

// The number of processes an MPI launcher says it started, from its environment (Open MPI,
// PMIx as under Slurm, MPICH's PMI); 0 when no launcher started this one.
int launched_processes();
// The number of those processes on this machine (1 when the launcher does not say).
int processes_on_this_node();

}  // namespace neuroshard::ensemble
