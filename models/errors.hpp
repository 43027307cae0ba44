#pragma once
// Exceptions thrown by the models library. Input problems (bad parameters, malformed files)
// are InputError, one branch of the project's input errors (dem::InputError is the base, as
// for study::StudyError and calibrate::InputError); numerical failures inside CVODE or Ceres
// are SolverError. CLIs catch both and exit non-zero.
#include <stdexcept>
#include <string>

#include "dem/conventions.hpp"

namespace creepdem::models {

class InputError : public ::creepdem::dem::InputError {
 public:
  using ::creepdem::dem::InputError::InputError;
};

class SolverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace creepdem::models
