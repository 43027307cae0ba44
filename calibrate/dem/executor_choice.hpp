#pragma once
// How a DEM command-line program picks its batch executor (calibrate/executor.hpp): under
// `mpirun -n K` with K > 1 an MpiFarm over the ranks (ranks > 0 only serve evaluations),
// otherwise `workers` local threads (1 = serial). Header-only because CREEPDEM_HAVE_MPI is a
// per-program definition (set where the program links creepdem::calibrate_mpi); include it
// only from such a program's main file.
#include <cstddef>
#include <memory>

#include "calibrate/executor.hpp"
#ifdef CREEPDEM_HAVE_MPI
#include "calibrate/mpi_farm.hpp"
#endif

namespace creepdem::calibrate::dem {

class ExecutorChoice {
 public:
#ifdef CREEPDEM_HAVE_MPI
  ExecutorChoice(Model& model, std::size_t workers, const MpiSession& mpi) {
    if (mpi.size() > 1) {
      farm_ = std::make_unique<MpiFarm>(model);
      return;
    }
    local(workers);
  }
#else
  ExecutorChoice(Model& /*model*/, std::size_t workers) { local(workers); }
#endif

  // False on MPI ranks > 0: those call serve() and leave.
  [[nodiscard]] bool is_root() const {
#ifdef CREEPDEM_HAVE_MPI
    if (farm_) return farm_->is_root();
#endif
    return true;
  }
  // Ranks > 0: evaluate until rank 0 calls finish().
  void serve() {
#ifdef CREEPDEM_HAVE_MPI
    if (farm_) farm_->serve();
#endif
  }
  // Rank 0: release the other ranks (also done by the destructor).
  void finish() {
#ifdef CREEPDEM_HAVE_MPI
    if (farm_) farm_->shutdown();
#endif
  }
  [[nodiscard]] BatchExecutor& executor() {
#ifdef CREEPDEM_HAVE_MPI
    if (farm_) return *farm_;
#endif
    return *local_;
  }
  [[nodiscard]] std::size_t ranks() const {
#ifdef CREEPDEM_HAVE_MPI
    if (farm_) return farm_->concurrency();
#endif
    return 1;
  }
  [[nodiscard]] std::size_t concurrency() const {
#ifdef CREEPDEM_HAVE_MPI
    if (farm_) return farm_->concurrency();
#endif
    return local_->concurrency();
  }

 private:
  void local(std::size_t workers) {
    if (workers <= 1)
      local_ = std::make_unique<SerialExecutor>();
    else
      local_ = std::make_unique<ThreadPoolExecutor>(workers);
  }
  std::unique_ptr<BatchExecutor> local_;
#ifdef CREEPDEM_HAVE_MPI
  std::unique_ptr<MpiFarm> farm_;  // declared last: destroyed first, releasing the ranks
#endif
};

}  // namespace creepdem::calibrate::dem
