#include "model/distributed.hpp"

#include <astromic/errors.hpp>
#include <cstdlib>
#include <exception>

#include "model/parallel.hpp"

#if defined(ASTROMIC_WITH_MPI)
// The C API only: the deprecated C++ bindings do not compile cleanly.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace astromic::model {

namespace {

bool mpi_active() {
#if defined(ASTROMIC_WITH_MPI)
  int initialized = 0, finalized = 0;
  MPI_Initialized(&initialized);
  MPI_Finalized(&finalized);
  return initialized && !finalized;
#else
  return false;
#endif
}

// Unit outcome on the wire: status byte ('o' ok, 'c' convergence error,
// 'e' other error) followed by the result or the message.
std::string run_unit(const std::function<std::string(std::size_t)>& task, std::size_t i) {
  try {
    return "o" + task(i);
  } catch (const ConvergenceError& e) {
    return std::string("c") + e.what();
  } catch (const std::exception& e) {
    return std::string("e") + e.what();
  }
}

#if defined(ASTROMIC_WITH_MPI)
// Every rank's strings, concatenated in rank order, on every rank.
std::vector<std::string> gather_all(const std::vector<std::string>& mine) {
  int ranks = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  std::string packed;
  std::vector<long long> lengths;
  for (const auto& s : mine) {
    packed += s;
    lengths.push_back(static_cast<long long>(s.size()));
  }
  // Lengths first (count per rank, then each unit's length), then bytes.
  const int my_units = static_cast<int>(mine.size());
  std::vector<int> units(ranks);
  MPI_Allgather(&my_units, 1, MPI_INT, units.data(), 1, MPI_INT, MPI_COMM_WORLD);
  std::vector<int> displacement(ranks, 0);
  int total_units = 0;
  for (int r = 0; r < ranks; ++r) {
    displacement[r] = total_units;
    total_units += units[r];
  }
  std::vector<long long> all_lengths(static_cast<std::size_t>(total_units));
  MPI_Gatherv(lengths.data(), my_units, MPI_LONG_LONG, all_lengths.data(), units.data(),
              displacement.data(), MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  MPI_Bcast(all_lengths.data(), total_units, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  std::vector<int> bytes(ranks, 0), byte_displacement(ranks, 0);
  long long total_bytes = 0;
  for (int r = 0, u = 0; r < ranks; ++r) {
    long long b = 0;
    for (int k = 0; k < units[r]; ++k) b += all_lengths[static_cast<std::size_t>(u++)];
    if (total_bytes + b > 2147483647LL)
      throw std::runtime_error("work-unit results exceed 2 GB; split the run");
    bytes[r] = static_cast<int>(b);
    byte_displacement[r] = static_cast<int>(total_bytes);
    total_bytes += b;
  }
  std::string all(static_cast<std::size_t>(total_bytes), '\0');
  MPI_Gatherv(packed.data(), static_cast<int>(packed.size()), MPI_CHAR, all.data(), bytes.data(),
              byte_displacement.data(), MPI_CHAR, 0, MPI_COMM_WORLD);
  MPI_Bcast(all.data(), static_cast<int>(total_bytes), MPI_CHAR, 0, MPI_COMM_WORLD);
  std::vector<std::string> out;
  out.reserve(static_cast<std::size_t>(total_units));
  std::size_t at = 0;
  for (long long n : all_lengths) {
    out.push_back(all.substr(at, static_cast<std::size_t>(n)));
    at += static_cast<std::size_t>(n);
  }
  return out;
}
#endif

}  // namespace

int launcher_world_size() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "MPI_LOCALNRANKS"}) {
    if (const char* value = std::getenv(name)) {
      const int n = std::atoi(value);
      if (n > 0) return n;
    }
  }
  // PMIx sets a rank but not always a size: assume more than one.
  if (std::getenv("PMIX_RANK")) return 2;
  return 1;
}

RankSession::RankSession(int& argc, char**& argv) {
  const int launched = launcher_world_size();
#if defined(ASTROMIC_WITH_MPI)
  const bool under_launcher = launched > 1 || std::getenv("OMPI_COMM_WORLD_SIZE") ||
                              std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK");
  if (under_launcher) {
    int provided = 0;
    // Threads work inside a rank; only the main thread calls MPI.
    if (MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided) == MPI_SUCCESS)
      initialised_ = true;
    else
      refusal_ = "MPI_Init_thread failed";
  }
#else
  (void)argc;
  (void)argv;
  if (launched > 1) {
    refusal_ = "this astromic was built without MPI, but was started as one of " +
               std::to_string(launched) +
               " ranks (mpirun/srun): each would run the whole study. Run it without mpirun, "
               "or rebuild with MPI (libopenmpi-dev; scripts/install-deps, cmake "
               "-DASTROMIC_MPI=ON)";
  }
#endif
}

RankSession::~RankSession() {
#if defined(ASTROMIC_WITH_MPI)
  if (initialised_) MPI_Finalize();
#endif
}

bool broadcast_flag(bool flag) {
#if defined(ASTROMIC_WITH_MPI)
  if (world_size() > 1) {
    int value = flag ? 1 : 0;
    MPI_Bcast(&value, 1, MPI_INT, 0, MPI_COMM_WORLD);
    return value != 0;
  }
#endif
  return flag;
}

bool built_with_mpi() {
#if defined(ASTROMIC_WITH_MPI)
  return true;
#else
  return false;
#endif
}

int world_size() {
#if defined(ASTROMIC_WITH_MPI)
  if (mpi_active()) {
    int n = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &n);
    return n;
  }
#endif
  return 1;
}

int world_rank() {
#if defined(ASTROMIC_WITH_MPI)
  if (mpi_active()) {
    int r = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &r);
    return r;
  }
#endif
  return 0;
}

std::vector<std::string> distributed_for(std::size_t count, int threads,
                                         const std::function<std::string(std::size_t)>& task,
                                         const std::function<std::string(std::size_t)>& describe) {
  const int ranks = world_size(), rank = world_rank();
  const std::size_t begin = block_begin(count, rank, ranks);
  const std::size_t end = block_begin(count, rank + 1, ranks);
  std::vector<std::string> mine(end - begin);
  parallel_for(mine.size(), threads, [&](std::size_t k) { mine[k] = run_unit(task, begin + k); });
  std::vector<std::string> all;
#if defined(ASTROMIC_WITH_MPI)
  if (ranks > 1) {
    all = gather_all(mine);
  } else {
    all = std::move(mine);
  }
#else
  all = std::move(mine);
#endif
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (!all[i].empty() && all[i][0] == 'o') continue;
    const bool convergence = !all[i].empty() && all[i][0] == 'c';
    const std::string message = all[i].empty() ? std::string("no result") : all[i].substr(1);
    throw WorkUnitError("work unit " + std::to_string(i) + " (" + describe(i) + "): " + message,
                        convergence);
  }
  for (auto& s : all) s.erase(0, 1);
  return all;
}

}  // namespace astromic::model
