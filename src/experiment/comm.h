// Comm: how the runs of an experiment are spread over processes. The default is one process;
// the CLI supplies an MPI implementation when it runs under mpirun. Ranks share nothing but
// what passes through here (a shared filesystem is not assumed).
#pragma once

#include <string>
#include <vector>

namespace lfgen::experiment {

class Comm {
 public:
  virtual ~Comm() = default;
  virtual int rank() const { return 0; }
  virtual int size() const { return 1; }
  // Every rank passes its items; every rank gets all items of all ranks (rank 0's first).
  virtual std::vector<std::string> all_gather(const std::vector<std::string>& mine) { return mine; }
};

}  // namespace lfgen::experiment
