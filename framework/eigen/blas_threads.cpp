#include "eigen/blas_threads.hpp"

// Weak, so that the program still links and runs with another BLAS
// (reference BLAS, BLIS, MKL) in OpenBLAS's place.
extern "C" {
__attribute__((weak)) void openblas_set_num_threads(int threads);
__attribute__((weak)) int openblas_get_num_threads(void);
// OpenBLAS's own shutdown of its thread pool (what it runs before fork);
// with one thread set it does not start the pool again.
__attribute__((weak)) int blas_thread_shutdown_(void);
}

namespace astromic::eigen {

void keep_blas_single_threaded() {
  if (openblas_set_num_threads == nullptr) return;
  // Setting the count (even to 1) restarts a stopped pool, so only when
  // it is not 1 yet; the shutdown is a no-op when no pool runs.
  if (openblas_get_num_threads == nullptr || openblas_get_num_threads() != 1) {
    openblas_set_num_threads(1);
  }
  if (blas_thread_shutdown_ != nullptr) blas_thread_shutdown_();
}

}  // namespace astromic::eigen
