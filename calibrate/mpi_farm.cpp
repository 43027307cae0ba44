// The only file that talks to MPI (C API of OpenMPI 4.1).
#include "calibrate/mpi_farm.hpp"

#include <mpi.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <tuple>

#include "calibrate/errors.hpp"

namespace creepdem::calibrate {

namespace {

constexpr int kStop = 0;
constexpr int kEvaluate = 1;
constexpr int kResultTag = 17;

class Writer {
 public:
  void u64(std::uint64_t v) { raw(&v, sizeof v); }
  void f64(double v) { raw(&v, sizeof v); }  // same binary on every rank of one farm
  void str(const std::string& s) {
    u64(s.size());
    raw(s.data(), s.size());
  }
  std::vector<char>& bytes() { return b_; }

 private:
  void raw(const void* p, std::size_t n) {
    const auto* c = static_cast<const char*>(p);
    b_.insert(b_.end(), c, c + n);
  }
  std::vector<char> b_;
};

class Reader {
 public:
  explicit Reader(const std::vector<char>& b) : b_(b) {}
  std::uint64_t u64() {
    std::uint64_t v;
    raw(&v, sizeof v);
    return v;
  }
  double f64() {
    double v;
    raw(&v, sizeof v);
    return v;
  }
  std::string str() {
    const std::uint64_t n = u64();
    check(n);
    std::string s(b_.data() + pos_, n);
    pos_ += n;
    return s;
  }

 private:
  void check(std::size_t n) const {
    if (pos_ + n > b_.size()) throw EvaluationError("MPI farm: truncated message");
  }
  void raw(void* p, std::size_t n) {
    check(n);
    std::memcpy(p, b_.data() + pos_, n);
    pos_ += n;
  }
  const std::vector<char>& b_;
  std::size_t pos_ = 0;
};

void check_mpi(int rc, const char* what) {
  if (rc != MPI_SUCCESS) throw EvaluationError(std::string("MPI farm: ") + what + " failed");
}

void bcast_bytes(std::vector<char>& b) {
  std::uint64_t n = b.size();
  check_mpi(MPI_Bcast(&n, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD), "MPI_Bcast(size)");
  b.resize(n);
  if (n > 0)
    check_mpi(MPI_Bcast(b.data(), static_cast<int>(n), MPI_CHAR, 0, MPI_COMM_WORLD),
              "MPI_Bcast(batch)");
}

std::vector<EvaluationRequest> decode_batch(const std::vector<char>& b) {
  Reader r(b);
  std::vector<EvaluationRequest> batch(r.u64());
  for (auto& q : batch) {
    q.specimen_seed = r.u64();
    const std::uint64_t n = r.u64();
    for (std::uint64_t k = 0; k < n; ++k) {
      std::string name = r.str();
      q.parameters[name] = r.f64();
    }
  }
  return batch;
}

// Evaluates this rank's share (i % size == rank) and encodes (index, outcome) records.
std::vector<char> evaluate_share(
    Model& model, const std::vector<EvaluationRequest>& batch, int rank, int size,
    std::vector<std::tuple<std::size_t, Evaluation, std::string>>* local) {
  Writer w;
  for (std::size_t i = static_cast<std::size_t>(rank); i < batch.size();
       i += static_cast<std::size_t>(size)) {
    Evaluation e;
    std::string error;
    try {
      e = model.evaluate(batch[i].parameters, batch[i].specimen_seed);
    } catch (const std::exception& x) {
      error = x.what();
    }
    if (local != nullptr) {
      local->emplace_back(i, std::move(e), std::move(error));
      continue;
    }
    w.u64(i);
    w.str(error);
    w.u64(e.feasible ? 1 : 0);
    w.str(e.note);
    w.u64(e.responses.size());
    for (const auto& [k, v] : e.responses) {
      w.str(k);
      w.f64(v);
    }
  }
  return std::move(w.bytes());
}

}  // namespace

MpiSession::MpiSession(int& argc, char**& argv) {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) {
    check_mpi(MPI_Init(&argc, &argv), "MPI_Init");
    owns_ = true;
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
  if (owns_) MPI_Finalize();
}

MpiFarm::MpiFarm(Model& model) : model_(model) {
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiFarm::~MpiFarm() {
  if (is_root() && !stopped_) {
    int cmd = kStop;
    MPI_Bcast(&cmd, 1, MPI_INT, 0, MPI_COMM_WORLD);  // no throw from a destructor
  }
}

void MpiFarm::shutdown() {
  if (!is_root() || stopped_) return;
  int cmd = kStop;
  check_mpi(MPI_Bcast(&cmd, 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Bcast(stop)");
  stopped_ = true;
}

std::vector<Evaluation> MpiFarm::evaluate(Model& model, const std::vector<EvaluationRequest>& batch,
                                          const Completion& done) {
  if (!is_root())
    throw EvaluationError("MpiFarm::evaluate called on rank " + std::to_string(rank_));
  if (stopped_) throw EvaluationError("MpiFarm::evaluate after shutdown");
  int cmd = kEvaluate;
  check_mpi(MPI_Bcast(&cmd, 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Bcast(command)");
  Writer w;
  w.u64(batch.size());
  for (const auto& q : batch) {
    w.u64(q.specimen_seed);
    w.u64(q.parameters.size());
    for (const auto& [k, v] : q.parameters) {
      w.str(k);
      w.f64(v);
    }
  }
  bcast_bytes(w.bytes());

  std::vector<Evaluation> out(batch.size());
  // Rank 0's own failures are collected, not thrown, until every worker has answered, so the
  // ranks stay in step for the next batch.
  std::vector<std::tuple<std::size_t, Evaluation, std::string>> mine;
  evaluate_share(model, batch, 0, size_, &mine);
  std::string errors;
  std::vector<char> failed(batch.size(), 0);
  for (auto& [i, e, err] : mine) {
    failed[i] = !err.empty();
    if (!err.empty()) errors += "\n  rank 0, item " + std::to_string(i) + ": " + err;
    out[i] = std::move(e);
  }
  for (int src = 1; src < size_; ++src) {
    MPI_Status st;
    check_mpi(MPI_Probe(src, kResultTag, MPI_COMM_WORLD, &st), "MPI_Probe");
    int n = 0;
    MPI_Get_count(&st, MPI_CHAR, &n);
    std::vector<char> b(static_cast<std::size_t>(n));
    check_mpi(MPI_Recv(b.data(), n, MPI_CHAR, src, kResultTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
              "MPI_Recv");
    Reader r(b);
    for (std::size_t i = static_cast<std::size_t>(src); i < batch.size();
         i += static_cast<std::size_t>(size_)) {
      const std::size_t idx = r.u64();
      const std::string err = r.str();
      Evaluation e;
      e.feasible = r.u64() != 0;
      e.note = r.str();
      const std::uint64_t m = r.u64();
      for (std::uint64_t k = 0; k < m; ++k) {
        std::string name = r.str();
        e.responses[name] = r.f64();
      }
      if (idx != i)
        throw EvaluationError("MPI farm: result order mismatch from rank " + std::to_string(src));
      failed[i] = !err.empty();
      if (!err.empty())
        errors += "\n  rank " + std::to_string(src) + ", item " + std::to_string(i) + ": " + err;
      out[i] = std::move(e);
    }
  }
  if (done)
    for (std::size_t i = 0; i < out.size(); ++i)
      if (!failed[i]) done(i, out[i]);
  if (!errors.empty()) throw EvaluationError("model failed during an MPI batch:" + errors);
  return out;
}

void MpiFarm::serve() {
  if (is_root()) return;
  for (;;) {
    int cmd = kStop;
    check_mpi(MPI_Bcast(&cmd, 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Bcast(command)");
    if (cmd == kStop) return;
    std::vector<char> b;
    bcast_bytes(b);
    const auto batch = decode_batch(b);
    std::vector<char> res = evaluate_share(model_, batch, rank_, size_, nullptr);
    check_mpi(
        MPI_Send(res.data(), static_cast<int>(res.size()), MPI_CHAR, 0, kResultTag, MPI_COMM_WORLD),
        "MPI_Send");
  }
}

}  // namespace creepdem::calibrate
