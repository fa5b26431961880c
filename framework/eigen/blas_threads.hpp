// One thread per BLAS call: the framework runs its own worker threads (and
// MPI ranks), so a BLAS thread pool would only oversubscribe the cores.
#pragma once

namespace astromic::eigen {

// Sets the linked OpenBLAS to one thread and stops the worker threads it
// started when it was loaded. Loading happens before main(), so setting
// OPENBLAS_NUM_THREADS from the program comes too late. A no-op for a BLAS
// that is not OpenBLAS. Call once, early, before any BLAS work.
void keep_blas_single_threaded();

}  // namespace astromic::eigen
