#pragma once
// Exceptions thrown by the calibrate library. Bad problem or option input is InputError (thrown
// before any evaluation); a model that throws, a broken cache file or an MPI failure is
// EvaluationError. An infeasible DEM sample is neither: it is Evaluation::feasible == false.
#include <stdexcept>
#include <string>

namespace creepdem::calibrate {

class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

class EvaluationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace creepdem::calibrate
