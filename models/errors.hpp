#pragma once
// Exceptions thrown by the models library. Input problems (bad parameters, malformed files)
// are InputError; numerical failures inside CVODE or Ceres are SolverError. CLIs catch both
// and exit non-zero.
#include <stdexcept>
#include <string>

namespace creepdem::models {

class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

class SolverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace creepdem::models
