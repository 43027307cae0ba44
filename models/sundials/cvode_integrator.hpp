#pragma once
// The only door to SUNDIALS 6.4 CVODE. RAII over SUNContext, N_Vector, SUNMatrix,
// SUNLinearSolver and the CVODE memory; SUNDIALS return flags become SolverError. Callers see
// plain doubles and spans, never a SUNDIALS type (BDF + dense direct solver, difference-quotient
// Jacobian: the creep systems are tiny and can be stiff when tau_K << stage length).
#include <cstddef>
#include <memory>
#include <span>
#include <vector>

namespace creepdem::models {

class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  [[nodiscard]] virtual std::size_t size() const = 0;
  virtual void rhs(double t, std::span<const double> y, std::span<double> ydot) = 0;
  [[nodiscard]] virtual std::size_t num_roots() const { return 0; }
  // Event functions g_k(t, y); CVODE locates their crossings from negative to positive.
  virtual void roots(double /*t*/, std::span<const double> /*y*/, std::span<double> /*g*/) {}
};

struct CvodeSettings {
  double relative_tolerance = 1e-10;
  std::vector<double> absolute_tolerance;  // one per state; empty = 1e-14 for all
  long max_steps = 200000;                 // per advance() call
  double max_step = 0.0;                   // [s]; 0 = unlimited
};

enum class AdvanceStatus { reached, root };

struct AdvanceResult {
  AdvanceStatus status = AdvanceStatus::reached;
  double time = 0.0;             // time reached (the root time when status == root)
  std::vector<int> roots_found;  // per root function: 0 or +-1 (direction)
};

class CvodeIntegrator {
 public:
  // The system must outlive the integrator.
  CvodeIntegrator(OdeSystem& system, const CvodeSettings& settings);
  ~CvodeIntegrator();
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  // Restart at (t0, y0); used at every kink of the load history so the stage is integrated
  // without stepping across a discontinuity of dsigma/dt.
  void reinit(double t0, std::span<const double> y0);
  // Integrate towards tout without passing tstop (>= tout).
  [[nodiscard]] AdvanceResult advance(double tout, double tstop);
  [[nodiscard]] std::span<const double> state() const;
  [[nodiscard]] long steps_taken() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace creepdem::models
