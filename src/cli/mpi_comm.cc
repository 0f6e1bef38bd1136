// The MPI Comm of `lfgen experiment`: used when the process runs under mpirun (OpenMPI sets
// OMPI_COMM_WORLD_SIZE), else a one-process Comm. MPI stays out of the library: only the CLI
// links it.
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <mpi.h>

#include "experiment/comm.h"

namespace lfgen::cli {

namespace {

class MpiComm : public experiment::Comm {
 public:
  MpiComm() {
    int ready = 0;
    MPI_Initialized(&ready);
    if (!ready) MPI_Init(nullptr, nullptr);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiComm() override {
    int done = 0;
    MPI_Finalized(&done);
    if (!done) MPI_Finalize();
  }
  MpiComm(const MpiComm&) = delete;
  MpiComm& operator=(const MpiComm&) = delete;

  int rank() const override { return rank_; }
  int size() const override { return size_; }

  std::vector<std::string> all_gather(const std::vector<std::string>& mine) override {
    // Pack this rank's items as [count][len, bytes]..., gather the sizes, then the bytes.
    std::string packed;
    auto put = [&packed](unsigned long long v) {
      packed.append(reinterpret_cast<const char*>(&v), sizeof v);
    };
    put(mine.size());
    for (const auto& s : mine) {
      put(s.size());
      packed += s;
    }
    const int my_len = static_cast<int>(packed.size());
    std::vector<int> lens(size_), displs(size_);
    MPI_Allgather(&my_len, 1, MPI_INT, lens.data(), 1, MPI_INT, MPI_COMM_WORLD);
    int total = 0;
    for (int r = 0; r < size_; ++r) {
      displs[r] = total;
      total += lens[r];
    }
    std::string all(static_cast<std::size_t>(total), '\0');
    MPI_Allgatherv(packed.data(), my_len, MPI_CHAR, all.data(), lens.data(), displs.data(),
                   MPI_CHAR, MPI_COMM_WORLD);
    std::vector<std::string> out;
    std::size_t pos = 0;
    auto get = [&all, &pos] {
      unsigned long long v = 0;
      all.copy(reinterpret_cast<char*>(&v), sizeof v, pos);
      pos += sizeof v;
      return v;
    };
    for (int r = 0; r < size_; ++r) {
      pos = static_cast<std::size_t>(displs[r]);
      const auto n = get();
      for (unsigned long long i = 0; i < n; ++i) {
        const auto len = get();
        out.push_back(all.substr(pos, len));
        pos += len;
      }
    }
    return out;
  }

 private:
  int rank_ = 0;
  int size_ = 1;
};

}  // namespace

std::unique_ptr<experiment::Comm> make_comm() {
  if (std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr) return std::make_unique<MpiComm>();
  return std::make_unique<experiment::Comm>();
}

}  // namespace lfgen::cli
