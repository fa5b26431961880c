// Re(q^H M q) for a complex vector q and a real matrix M: kinetic energies
// and family fractions of complex mode shapes. With q = x + i y,
//   q^H M q = x^T M x + y^T M y + i (x^T M y - y^T M x),
// so the real part needs only real products, whatever the symmetry of M,
// and no complex copy of M (Eigen's q.adjoint() * M.cast<complex>() * q
// builds that copy lazily, element by element, on every call).
#pragma once

#include <Eigen/Core>
#include <stdexcept>

namespace astromic::eigen {

/// Re(q^H M q); M square, of q's length.
inline double real_quadratic_form(const Eigen::Ref<const Eigen::VectorXcd>& q,
                                  const Eigen::Ref<const Eigen::MatrixXd>& m) {
  const Eigen::Index n = q.size();
  if (m.rows() != n || m.cols() != n)
    throw std::invalid_argument("real_quadratic_form: matrix and vector sizes differ");
  double sum = 0.0;
  for (Eigen::Index j = 0; j < n; ++j) {
    const double xj = q[j].real(), yj = q[j].imag();
    double column = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) column += m(i, j) * (q[i].real() * xj + q[i].imag() * yj);
    sum += column;
  }
  return sum;
}

}  // namespace astromic::eigen
