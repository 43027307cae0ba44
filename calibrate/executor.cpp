#include "calibrate/executor.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>

namespace creepdem::calibrate {

std::vector<Evaluation> SerialExecutor::evaluate(Model& model,
                                                 const std::vector<EvaluationRequest>& batch,
                                                 const Completion& done) {
  std::vector<Evaluation> out;
  out.reserve(batch.size());
  for (const auto& r : batch) {
    out.push_back(model.evaluate(r.parameters, r.specimen_seed));
    if (done) done(out.size() - 1, out.back());
  }
  return out;
}

ThreadPoolExecutor::ThreadPoolExecutor(std::size_t workers)
    : workers_(workers > 0 ? workers : std::max(1u, std::thread::hardware_concurrency())) {}

std::vector<Evaluation> ThreadPoolExecutor::evaluate(Model& model,
                                                     const std::vector<EvaluationRequest>& batch,
                                                     const Completion& done) {
  std::vector<Evaluation> out(batch.size());
  std::vector<std::exception_ptr> errors(batch.size());
  std::atomic<std::size_t> next{0};
  std::mutex done_mutex;
  auto work = [&] {
    for (std::size_t i = next++; i < batch.size(); i = next++) {
      try {
        out[i] = model.evaluate(batch[i].parameters, batch[i].specimen_seed);
        if (done) {
          const std::lock_guard<std::mutex> lock(done_mutex);
          done(i, out[i]);
        }
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  const std::size_t n = std::min(workers_, batch.size());
  model.set_concurrent_evaluations(std::max<std::size_t>(n, 1));
  if (n <= 1) {
    work();
  } else {
    std::vector<std::jthread> threads;
    threads.reserve(n);
    for (std::size_t t = 0; t < n; ++t) threads.emplace_back(work);
  }  // jthreads join here
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
  return out;
}

}  // namespace creepdem::calibrate
