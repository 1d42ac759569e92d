#include "neuroshard/ensemble/communicator.hpp"

#include <cstdlib>
#include <initializer_list>
#include <string>

namespace neuroshard::ensemble {

void SerialCommunicator::abort(int status) const { std::exit(status); }

const Communicator& serial_communicator() {
  static const SerialCommunicator serial;
  return serial;
}

namespace {
// The first of the variables that holds a positive number, or 0.
int positive_from_environment(std::initializer_list<const char*> variables) {
  for (const char* variable : variables) {
    const char* value = std::getenv(variable);
    if (value == nullptr || *value == '\0') continue;
    char* end = nullptr;
    const long n = std::strtol(value, &end, 10);
    if (*end == '\0' && n > 0) return static_cast<int>(n);
  }
  return 0;
}
}  // namespace

int launched_processes() {
  // The size of the job as the common launchers export it.
  if (const int n = positive_from_environment({"OMPI_COMM_WORLD_SIZE", "PMIX_SIZE", "PMI_SIZE", "SLURM_NTASKS"}); n > 0)
    return std::getenv("PMIX_RANK") || std::getenv("PMI_RANK") || std::getenv("OMPI_COMM_WORLD_RANK") ? n : 0;
  // Slurm's PMIx plugin sets the rank but not always the size.
  return std::getenv("PMIX_RANK") != nullptr ? 1 : 0;
}

int processes_on_this_node() {
  const int n = positive_from_environment({"OMPI_COMM_WORLD_LOCAL_SIZE", "MPI_LOCALNRANKS", "SLURM_NTASKS_PER_NODE"});
  return n > 0 ? n : 1;
}

}  // namespace neuroshard::ensemble
