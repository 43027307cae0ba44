#pragma once
// Batch evaluation back ends. A batch is identified by index: result i always belongs to
// request i, whichever worker ran it, so results do not depend on the number of workers.
#include <cstddef>
#include <functional>
#include <vector>

#include "calibrate/objective.hpp"

namespace creepdem::calibrate {

// Called once per finished item (its index in the batch and its result) as soon as it is done,
// never concurrently: the caller can store each result and report progress during a long batch,
// so a kill loses only the evaluations still running.
using Completion = std::function<void(std::size_t, const Evaluation&)>;

class BatchExecutor {
 public:
  virtual ~BatchExecutor() = default;
  virtual std::vector<Evaluation> evaluate(Model& model,
                                           const std::vector<EvaluationRequest>& batch,
                                           const Completion& done) = 0;
  std::vector<Evaluation> evaluate(Model& model, const std::vector<EvaluationRequest>& batch) {
    return evaluate(model, batch, Completion{});
  }
  [[nodiscard]] virtual std::size_t concurrency() const = 0;
};

class SerialExecutor final : public BatchExecutor {
 public:
  using BatchExecutor::evaluate;
  std::vector<Evaluation> evaluate(Model& model, const std::vector<EvaluationRequest>& batch,
                                   const Completion& done) override;
  [[nodiscard]] std::size_t concurrency() const override { return 1; }
};

// std::thread workers pulling indices from a shared counter; the model must be thread-safe.
// A model exception is rethrown (the lowest failing index) after all workers joined.
class ThreadPoolExecutor final : public BatchExecutor {
 public:
  explicit ThreadPoolExecutor(std::size_t workers);  // 0 = std::thread::hardware_concurrency()
  using BatchExecutor::evaluate;
  std::vector<Evaluation> evaluate(Model& model, const std::vector<EvaluationRequest>& batch,
                                   const Completion& done) override;
  [[nodiscard]] std::size_t concurrency() const override { return workers_; }

 private:
  std::size_t workers_;
};

}  // namespace creepdem::calibrate
