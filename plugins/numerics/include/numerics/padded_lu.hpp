// LU with partial pivoting of a small dense complex system stored as an
// augmented matrix [A | B] in padded rows, real and imaginary parts apart.
// At the sizes of the cascade collocation systems (n ~ 10-250) this is
// several times faster than LAPACK's zgesv, whose call overhead dominates,
// and it brings no BLAS threads into the process.
#pragma once

#include <cstddef>
#include <vector>

namespace astromic::numerics {

/// Doubles per row of an n x (n + rhs) augmented matrix padded to whole
/// vectors of kMaxLanes (every instruction set sees the same layout).
std::size_t padded_row_length(int n, int rhs);

/// The first 64-byte aligned double of `storage`, grown so that `count`
/// doubles follow it (their values unspecified): scratch rows for solve_padded.
double* aligned_doubles(std::vector<double>& storage, std::size_t count);

/// Solves A X = B for [A | B] (n rows of row_length doubles in `re` and `im`,
/// row_length = padded_row_length(n, rhs), the padding zero; `re` and `im`
/// 64-byte aligned). X replaces B; A is left unspecified (its LU factors,
/// rows pivoted). Returns false if A is singular or a pivot is not finite.
/// Rows whose multiplier is zero are skipped. The back substitution reduces its dot
/// products as eight partial sums (one per position modulo 8) whatever the
/// vector length and subtracts them in a fixed `order`, so that all
/// instruction sets give the same bits: added in a tree, then subtracted
/// (smith_subsonic), or subtracted one by one in position order
/// (adamczyk_goldstein). The two round differently; each caller keeps the
/// order its published results were made with.
enum class PartialSums { tree, in_position_order };
bool solve_padded(double* re, double* im, int n, int rhs, int row_length,
                  PartialSums order = PartialSums::tree);

}  // namespace astromic::numerics
