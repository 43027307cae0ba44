#pragma once
// Exceptions thrown by the calibrate library. Bad problem or option input is InputError (thrown
// before any evaluation), one branch of the project's input errors (dem::InputError, the base
// that study::StudyError and models::InputError also derive from); a model that throws, a
// broken cache file or an MPI failure is EvaluationError. An infeasible DEM sample is neither:
// it is Evaluation::feasible == false.
#include <stdexcept>
#include <string>

#include "dem/conventions.hpp"

namespace creepdem::calibrate {

class InputError : public ::creepdem::dem::InputError {
 public:
  using ::creepdem::dem::InputError::InputError;
};

class EvaluationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace creepdem::calibrate
