// The world of a build without MPI: one process. Started as several, each would run the whole
// protocol into the same folder, so that is refused.
#include <fmt/format.h>

#include "neuroshard/core/error.hpp"
#include "neuroshard/ensemble/communicator.hpp"

namespace neuroshard::ensemble {

bool built_with_mpi() { return false; }

std::unique_ptr<Communicator> open_world() {
  if (const int processes = launched_processes(); processes > 1)
    throw Error(fmt::format("started as {} processes by an MPI launcher, but this neuroshard was built without MPI "
                            "(NEUROSHARD_MPI=OFF): rebuild with MPI or run one process",
                            processes));
  return std::make_unique<SerialCommunicator>();
}

}  // namespace neuroshard::ensemble
