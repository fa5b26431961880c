// Independent work units spread over MPI ranks (when astromic is built with
// MPI and started by mpirun/srun) and, inside each rank, over threads
// (model::parallel_for). Units are split by index: rank k of P takes the
// contiguous block [k U / P, (k + 1) U / P). Each unit's result is a byte
// string (ByteWriter); rank 0 gathers them with MPI_Gatherv in unit order
// and broadcasts the whole list, so every rank goes on with the same
// results and reduces them in unit order: the output does not depend on the
// rank or thread count. docs/running-on-a-cluster.md has the details.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace astromic::model {

/// Appends plain values to a byte string (host byte order: all ranks of a
/// run are one kind of machine).
class ByteWriter {
 public:
  ByteWriter& real(double x) { return raw(&x, sizeof x); }
  ByteWriter& integer(std::int64_t x) { return raw(&x, sizeof x); }
  ByteWriter& text(const std::string& s) {
    integer(static_cast<std::int64_t>(s.size()));
    bytes_ += s;
    return *this;
  }
  ByteWriter& reals(const std::vector<double>& v) {
    integer(static_cast<std::int64_t>(v.size()));
    for (double x : v) real(x);
    return *this;
  }
  std::string take() { return std::move(bytes_); }

 private:
  ByteWriter& raw(const void* p, std::size_t n) {
    bytes_.append(static_cast<const char*>(p), n);
    return *this;
  }
  std::string bytes_;
};

class ByteReader {
 public:
  explicit ByteReader(const std::string& bytes) : bytes_(bytes) {}
  double real() {
    double x;
    raw(&x, sizeof x);
    return x;
  }
  std::int64_t integer() {
    std::int64_t x;
    raw(&x, sizeof x);
    return x;
  }
  std::string text() {
    const auto n = static_cast<std::size_t>(integer());
    check(n);
    std::string s = bytes_.substr(at_, n);
    at_ += n;
    return s;
  }
  std::vector<double> reals() {
    const auto n = static_cast<std::size_t>(integer());
    std::vector<double> v(n);
    for (auto& x : v) x = real();
    return v;
  }

 private:
  void check(std::size_t n) const {
    if (at_ + n > bytes_.size()) throw std::runtime_error("internal: truncated work-unit result");
  }
  void raw(void* p, std::size_t n) {
    check(n);
    std::memcpy(p, bytes_.data() + at_, n);
    at_ += n;
  }
  const std::string& bytes_;
  std::size_t at_ = 0;
};

/// A work unit that failed, on whichever rank: thrown on every rank.
class WorkUnitError : public std::runtime_error {
 public:
  WorkUnitError(const std::string& message, bool convergence)
      : std::runtime_error(message), convergence_(convergence) {}
  /// The unit failed with astromic::ConvergenceError.
  bool convergence() const { return convergence_; }

 private:
  bool convergence_;
};

/// Ranks of this run (1 without MPI) and this process' rank (0 without MPI).
int world_size();
int world_rank();
/// Whether this binary was built with MPI.
bool built_with_mpi();

/// Runs task(i) for i = 0 .. count-1, this rank's block on `threads`
/// threads, and returns every unit's result on every rank. When units fail,
/// the one with the lowest index is thrown (WorkUnitError, "work unit i
/// (describe(i)): message") on every rank, after all have finished.
std::vector<std::string> distributed_for(std::size_t count, int threads,
                                         const std::function<std::string(std::size_t)>& task,
                                         const std::function<std::string(std::size_t)>& describe);

/// MPI for the life of the process (main): initialised only when a
/// launcher (mpirun, srun) started this process. A build without MPI that
/// is started as one of several ranks refuses to run: each rank would
/// compute and write the whole study.
class RankSession {
 public:
  RankSession(int& argc, char**& argv);
  ~RankSession();
  RankSession(const RankSession&) = delete;
  RankSession& operator=(const RankSession&) = delete;
  /// Empty when fine; else why this process must not run.
  const std::string& refusal() const { return refusal_; }

 private:
  std::string refusal_;
  bool initialised_ = false;
};

/// Ranks the launcher says this job has (environment of Open MPI, PMI or
/// PMIx; 1 when started directly).
int launcher_world_size();

/// Rank 0's flag on every rank (true without MPI).
bool broadcast_flag(bool flag);

/// The block of units rank `rank` of `ranks` runs.
inline std::size_t block_begin(std::size_t count, int rank, int ranks) {
  return count * static_cast<std::size_t>(rank) / static_cast<std::size_t>(ranks);
}

}  // namespace astromic::model
