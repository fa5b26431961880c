// astromic command line: config -> plugins -> assembled problem -> solver ->
// results -> plots. Exit codes: 0 success, 1 analysis failed, 2 usage or
// config error.
#include <cstdlib>
#include <exception>
#include <iostream>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "cli/commands.hpp"
#include "eigen/blas_threads.hpp"
#include "model/distributed.hpp"

int main(int argc, char** argv) {
  // The aero plugins build and drop many matrices of 0.1-10 MB per strip.
  // With glibc's defaults each one is a fresh mmap whose pages fault in
  // again (5 % of a mistuned flutter boundary); kept in the heap they are
  // reused. Linux/glibc only.
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 256 * 1024 * 1024);
#endif
  // The framework runs its own threads, so BLAS must not add any: OpenBLAS
  // started a worker per core when the program was loaded, and the
  // variable below is for the child processes (plugin probes, mpirun).
  astromic::eigen::keep_blas_single_threaded();
  setenv("OPENBLAS_NUM_THREADS", "1", 1);
  // MPI (when started by mpirun/srun) for the whole run; ranks other than
  // 0 compute their share of the work units and print nothing.
  astromic::model::RankSession ranks(argc, argv);
  if (!ranks.refusal().empty()) {
    std::cerr << "astromic: " << ranks.refusal() << "\n";
    return 2;
  }
  std::ostream silent(nullptr);
  if (astromic::model::world_rank() != 0) {
    std::cout.rdbuf(silent.rdbuf());
    std::cerr.rdbuf(silent.rdbuf());
  }
  try {
    return astromic::cli::dispatch(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "astromic: internal error: " << e.what() << "\n";
    return 1;
  }
}
