// Collocation of the supersonic cascade: where a(x) may jump, the
// phase-free parts of a strip (pressure matrix and its inverse, wake
// response, per-image influence matrices, far-kernel samples; cached per
// thread), the solve per phase and the loads.
#include <Eigen/Dense>
#include <array>
#include <astromic/errors.hpp>
#include <cstdlib>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "cascade_internal.hpp"
#include "numerics/chebyshev.hpp"
#include "numerics/complex_dense.hpp"
#include "numerics/lanes.hpp"
#include "numerics/padded_lu.hpp"

namespace astromic::supersonic::detail {
namespace {

// Points of [0, 2] where a(x) may jump: where the Mach waves from the
// leading and trailing edges strike a blade, followed through their
// reflections. An up-going wave leaving blade 0's upper surface at b strikes
// blade 1's lower surface at b - (e - beta d) (blade-1 chord coordinate); a
// down-going wave leaving the lower surface at b strikes blade -1's upper
// surface at b + (e + beta d). Each reflection moves the wave downstream,
// so the chains are finite. (The superposition of sheets also produces
// "apparent" jumps where a wave would pass through a blade; they cancel
// between images, so a is smooth there.)
std::vector<double> breakpoints(const CascadeGeometry& g, double merge) {
  std::vector<double> pts = {0.0, 2.0};
  auto insert = [&](double x) {
    for (double q : pts)
      if (std::abs(q - x) < merge) return;
    pts.push_back(x);
  };
  // start[0]: lower-surface wave at the leading edge; start[1]: upper at the TE.
  const std::array<std::pair<double, bool>, 2> starts = {{{0.0, false}, {2.0, true}}};
  for (auto [b, upper] : starts) {
    for (int hop = 0; hop < 10000; ++hop) {
      if (upper) {
        b -= g.delta_minus;
        if (!(b > merge && b < 2.0 - merge)) break;
      } else {
        b += g.delta_plus;
        if (!(b < 2.0 - merge)) break;
      }
      upper = !upper;
      insert(b);
    }
  }
  std::sort(pts.begin(), pts.end());
  return pts;
}

// Effective oscillation margin of the upstream image series: the terms
// behave like q^{-1/2} e^{i q theta_+-} (acoustic part, |theta| = resonance
// margin) plus a vortical part with ratio e^{-k d - i (sigma + k e)}. The
// window's shape is tuned to the smallest of these "distances from the
// non-oscillating, non-decaying case".
double image_margin(const CascadeGeometry& g) {
  auto wrap = [](double a) {
    a = std::fmod(a + kPi, 2.0 * kPi);
    if (a < 0) a += 2.0 * kPi;
    return a - kPi;
  };
  const double root = std::sqrt(std::max(0.0, g.e * g.e - g.beta * g.beta * g.d * g.d));
  const double th_p = wrap(-g.sigma - g.lambda * (g.mach * g.e - root));
  const double th_m = wrap(-g.sigma - g.lambda * (g.mach * g.e + root));
  const double vort = std::hypot(g.k * g.d, wrap(g.sigma + g.k * g.e));
  return std::min({std::abs(th_p), std::abs(th_m), vort});
}

using Row = Eigen::Matrix<Complex, 1, Eigen::Dynamic>;

void add_point(const Mesh& mesh, Row& row, double u, Complex factor) {
  if (u <= 0.0 || u >= mesh.end()) return;
  const int pi = mesh.find_panel(u);
  double lag[kMaxNodes];
  mesh.lagrange(pi, u, lag);
  for (int k = 0; k < mesh.p(); ++k) row[mesh.panels()[pi].first + k] += factor * lag[k];
}

double scaled_panel_length(const CascadeGeometry& g, double h0) {
  const double omega_max = g.nu + g.lambda;
  return h0 / std::max(1.0, omega_max / 3.0);
}

// Solves a x = b (b: one column per right-hand side, replaced by x; a is
// left unspecified) by the padded-row LU of plugins/numerics.
void solve_in_place(Eigen::MatrixXcd& a, Eigen::MatrixXcd& b) {
  const int n = static_cast<int>(a.rows()), rhs = static_cast<int>(b.cols());
  const std::size_t row = numerics::padded_row_length(n, rhs);
  // Split rows, 64-byte aligned (whole AVX-512 vectors), the padding zero.
  thread_local std::vector<double> store;
  const std::size_t doubles = row * static_cast<std::size_t>(n);
  double* re = numerics::aligned_doubles(store, 2 * doubles);
  double* im = re + doubles;
  std::fill(re, re + 2 * doubles, 0.0);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      re[i * row + j] = a(i, j).real();
      im[i * row + j] = a(i, j).imag();
    }
  for (int j = 0; j < rhs; ++j)
    for (int i = 0; i < n; ++i) {
      re[i * row + n + j] = b(i, j).real();
      im[i * row + n + j] = b(i, j).imag();
    }
  bool finite = numerics::solve_padded(re, im, n, rhs, static_cast<int>(row),
                                       numerics::PartialSums::in_position_order);
  for (int j = 0; j < rhs && finite; ++j)
    for (int i = 0; i < n; ++i) {
      b(i, j) = Complex(re[i * row + n + j], im[i * row + n + j]);
      finite = finite && std::isfinite(b(i, j).real()) && std::isfinite(b(i, j).imag());
    }
  if (!finite)
    throw ConvergenceError("adamczyk_goldstein: singular or non-finite collocation system");
}

// c = alpha a b (+ c when accumulate) for column-major blocks (unit inner stride).
template <class A, class B, class C>
void multiply_add(Complex alpha, const A& a, const B& b, bool accumulate, C&& c) {
  numerics::complex_multiply(
      static_cast<int>(a.rows()), static_cast<int>(b.cols()), static_cast<int>(a.cols()), alpha,
      a.data(), static_cast<int>(a.outerStride()), b.data(), static_cast<int>(b.outerStride()),
      accumulate, c.data(), static_cast<int>(c.outerStride()));
}

// c = a b where a has a staircase of exact zeros: column l is zero above
// row first_row[l] (the image rows, where node i reaches only upstream of
// its Mach line). Each block of kRows rows of c is one product over the
// columns of a that are not zero in it (c written once: products of a few
// columns at a time were bound by the loads and stores of c). Every entry
// of c receives the same terms in the same order as in the full product,
// less exact zeros, so the result is the full product's.
void multiply_staircase(const Eigen::MatrixXcd& a, const Eigen::Ref<const Eigen::MatrixXcd>& b,
                        Eigen::MatrixXcd& c) {
  const int rows = static_cast<int>(a.rows()), inner = static_cast<int>(a.cols());
  c.setZero(rows, b.cols());
  std::vector<int> first_row(static_cast<std::size_t>(inner));
  for (int l = 0; l < inner; ++l) {
    int first = 0;
    while (first < rows && a(first, l) == Complex(0.0)) ++first;
    first_row[l] = first;
  }
  constexpr int kRows = 16;
  for (int r0 = 0; r0 < rows; r0 += kRows) {
    const int height = std::min(kRows, rows - r0);
    int width = 0;  // columns from `width` on are zero in these rows
    for (int l = 0; l < inner; ++l)
      if (first_row[l] < r0 + height) width = l + 1;
    if (width == 0) continue;
    multiply_add(1.0, a.block(r0, 0, height, width), b.topRows(width), false,
                 c.middleRows(r0, height));
  }
}

// c = a b where b is block lower triangular with square blocks of size p
// (P^{-1}): column block J of c needs the rows of b from block J on only.
void multiply_block_lower(const Eigen::Ref<const Eigen::MatrixXcd>& a, const Eigen::MatrixXcd& b,
                          int p, Eigen::Ref<Eigen::MatrixXcd> c) {
  const int n = static_cast<int>(b.cols());
  for (int start = 0; start < n; start += p) {
    const int width = std::min(p, n - start);
    multiply_add(1.0, a.rightCols(n - start), b.block(start, start, n - start, width), false,
                 c.middleCols(start, width));
  }
}

// target.leftCols(source.cols()) += factor * source, same row count
// (Eigen's expression for a complex scalar times a complex matrix was five
// times slower than this loop here).
void add_scaled(Eigen::MatrixXcd& target, Complex factor, const Eigen::MatrixXcd& source) {
  numerics::complex_add_scaled(target.data(), factor, source.data(),
                               static_cast<std::size_t>(source.size()));
}

// The p Gauss points t of the partial panel [a, x] and the kernel H(x - t)
// at them, in one batch (the pressure matrix and the image rows both
// integrate over the panel a node lies in, up to the node).
void partial_panel_kernel(const CascadeGeometry& g, const GaussRule& rule, int p, double a,
                          double x, double* t, Complex* h) {
  double r[kMaxNodes];
  for (int m = 0; m < p; ++m) {
    t[m] = 0.5 * (a + x) + 0.5 * (x - a) * rule.t[m];
    r[m] = x - t[m];
  }
  kernel_h_many(g, r, h, p);
}

// Blade pressure from the emitted downwash, p = (a + H * a) / beta, as a
// matrix on the blade nodes (Nystrom on full panels, Lagrange on the partial one).
Eigen::MatrixXcd pressure_matrix(const CascadeGeometry& g, const Mesh& mesh) {
  const int nb = mesh.n_blade(), p = mesh.p();
  Eigen::MatrixXcd to_p = Eigen::MatrixXcd::Identity(nb, nb);
  std::vector<Complex> phase_in(nb);
  for (int j = 0; j < nb; ++j) phase_in[j] = mesh.w(j) * unit_phase(g.nu * mesh.x(j));
  const GaussRule& rule = mesh.rule();
  double lag[kMaxNodes];
  std::vector<double> radius(nb);
  std::vector<Complex> kernel(nb);
  for (int i = 0; i < nb; ++i) {
    const double xi = mesh.x(i);
    const Complex phase_out = unit_phase(-g.nu * xi);
    const int last = mesh.find_panel(xi);
    const Panel& pn = mesh.panels()[last];
    for (int j = 0; j < pn.first; ++j) radius[j] = xi - mesh.x(j);
    kernel_h0_many(g, radius.data(), kernel.data(), pn.first);
    for (int j = 0; j < pn.first; ++j) to_p(i, j) += phase_out * phase_in[j] * kernel[j];
    // The own panel's part by a Gauss rule on [a, x_i].
    double t[kMaxNodes];
    Complex h[kMaxNodes];
    partial_panel_kernel(g, rule, p, pn.a, xi, t, h);
    for (int m = 0; m < p; ++m) {
      const Complex v = 0.5 * (xi - pn.a) * rule.w[m] * h[m];
      mesh.lagrange(last, t[m], lag);
      for (int k = 0; k < p; ++k) to_p(i, pn.first + k) += v * lag[k];
    }
  }
  return to_p / g.beta;
}

// The far kernel's parts that depend on neither the phase nor the blade
// mesh: its Chebyshev sample points and the pole-free contour with its
// exponential table. The rungs of the ladder with the same contour nodes
// share them, and the far-kernel samples of the phase last computed (a
// case's rungs follow each other on one thread), so that a second rung with
// the first one's contour adds no contour work.
struct FarParts {
  // Sample points r_c on [-2, 2]; cos(m theta_c), which give the Chebyshev
  // series from the samples.
  std::vector<double> far_r;
  Eigen::MatrixXd far_cos;
  // The contour built without cascade poles, which serves every phase whose
  // poles keep clear of it, and e^{s_n r_c} at its nodes (rows: samples r_c);
  // made when a phase first uses them.
  std::optional<FarContour> generic;
  Eigen::MatrixXcd far_exp;
  // K_far(r_c) of the last phase computed (every route gives the same bits
  // for the same phase, so reusing them changes no result).
  bool has_last = false;
  double last_sigma = 0.0;
  Eigen::VectorXcd last_kc;
};

// Everything of one solve that does not depend on the interblade phase: the
// mesh, the pressure matrix, and per blade image its influence matrix (wake
// response included). The 28 phases of a strip share it.
// The solve is posed for the blade pressure p (the emitted downwash is
// a = P^{-1} p): (P^{-1} + sum_n e^{i n sigma} T_n P^{-1} + K_far) p = w, so
// that every product with P is phase-free and done once.
struct SigmaFree {
  explicit SigmaFree(Mesh m) : mesh(std::move(m)) {}
  Mesh mesh;
  Eigen::MatrixXcd to_p;    // P: p = P a on the blade nodes
  Eigen::MatrixXcd from_p;  // P^{-1} (not for the isolated plate)
  // Per image n: its rows (downwash on blade 0 per unit sheet downwash at
  // the mesh nodes it reaches), without e^{i n sigma}.
  struct Image {
    int n;
    Eigen::MatrixXcd rows;       // nb x (nodes reached)
    Eigen::MatrixXcd influence;  // rows * response: T_n P^{-1}, made at the first phase
  };
  std::vector<Image> images;
  Eigen::MatrixXcd response;  // sheet downwash at all nodes per unit blade pressure
  // Far kernel (contour only): w_j K_far(x_i - x_j) is its Chebyshev series
  // summed at each node pair.
  std::shared_ptr<FarParts> far;
  std::vector<double> far_u;  // (x_i - x_j) / 2 for the pairs i >= j, column by column
  std::vector<double> far_w;  // 2 u^2 - 1 of those pairs
};

// Chebyshev points of [-2, 2] (the far kernel's samples), the cosines that
// give its Chebyshev series from them, and every node pair's (x_i - x_j) / 2.
void far_kernel_samples(int nc, FarParts& out) {
  out.far_r.resize(nc);
  out.far_cos.resize(nc, nc);
  // cos(m theta_c) = cos(pi j / (2 nc)) with j = m (2c + 1) mod 4 nc: 4 nc
  // cosines instead of nc^2.
  std::vector<double> cosines(static_cast<std::size_t>(4 * nc));
  for (int j = 0; j < 4 * nc; ++j) cosines[j] = std::cos(kPi * j / (2.0 * nc));
  for (int c = 0; c < nc; ++c) {
    out.far_r[c] = 2.0 * cosines[2 * c + 1];
    for (int m = 0; m < nc; ++m) out.far_cos(m, c) = cosines[(m * (2 * c + 1)) % (4 * nc)];
  }
  for (int c = 0; c < nc / 2; ++c) out.far_r[nc - 1 - c] = -out.far_r[c];
  if (nc % 2 == 1) out.far_r[nc / 2] = 0.0;
}

void node_pairs(const Mesh& mesh, SigmaFree& out) {
  const int nb = mesh.n_blade();
  out.far_u.clear();
  for (int j = 0; j < nb; ++j)
    for (int i = j; i < nb; ++i) out.far_u.push_back(0.5 * (mesh.x(i) - mesh.x(j)));
  out.far_w.resize(out.far_u.size());
  for (std::size_t q = 0; q < out.far_u.size(); ++q)
    out.far_w[q] = 2.0 * out.far_u[q] * out.far_u[q] - 1.0;
}

// w_j K_far(x_i - x_j) from the samples kc through the Chebyshev series
// K_far(r) = sum_m a_m T_m(r / 2), the Chebyshev interpolant of the samples,
// summed at each pair i >= j only. With u = r / 2 and w = 2 u^2 - 1, the even terms
// are sum a_2l T_l(w) and the odd ones u sum a_2l+1 V_l(w) (T_2l+1(u) = u V_l(w),
// V the third-kind polynomials); K_far(-r) flips the sign of the odd part, so
// one pair gives both entries (i, j) and (j, i), at half the work of summing
// every pair in full. The pairs form the inner, vectorisable loop. Added to
// `system` in place.
void far_kernel_by_series(const SigmaFree& parts, const Mesh& mesh, const Eigen::VectorXcd& kc,
                          Eigen::MatrixXcd& system) {
  const int nc = static_cast<int>(kc.size());
  const Eigen::VectorXcd a = parts.far->far_cos * kc * (2.0 / nc);  // a_0 doubled here
  const std::size_t pairs = parts.far_u.size();
  thread_local std::vector<double> a_re, a_im, even_re, even_im, odd_re, odd_im;
  a_re.resize(nc);
  a_im.resize(nc);
  for (int m = 0; m < nc; ++m) {
    a_re[m] = a[m].real();
    a_im[m] = a[m].imag();
  }
  even_re.resize(pairs);
  even_im.resize(pairs);
  odd_re.resize(pairs);
  odd_im.resize(pairs);
  numerics::chebyshev_even_odd_sums(a_re.data(), a_im.data(), nc, parts.far_w.data(), pairs,
                                    even_re.data(), even_im.data(), odd_re.data(), odd_im.data());
  const int nb = mesh.n_blade();
  std::size_t q = 0;
  for (int j = 0; j < nb; ++j)
    for (int i = j; i < nb; ++i, ++q) {
      const double u = parts.far_u[q];
      const Complex even(even_re[q], even_im[q]);
      const Complex odd(u * odd_re[q], u * odd_im[q]);
      system(i, j) += mesh.w(j) * (even + odd);
      if (i != j) system(j, i) += mesh.w(i) * (even - odd);
    }
}

// The inverse of P. P is block lower triangular with p x p diagonal blocks
// (the pressure at a node depends on the downwash upstream of it and on its
// own panel's), and so is its inverse: block forward substitution,
// X_II = P_II^{-1} (E_I - P_I,<I X_<I), costs a quarter of an LU with nb
// right-hand sides.
Eigen::MatrixXcd block_lower_inverse(const Eigen::MatrixXcd& to_p, int p) {
  const int nb = static_cast<int>(to_p.rows());
  Eigen::MatrixXcd inverse = Eigen::MatrixXcd::Zero(nb, nb);
  for (int start = 0; start < nb; start += p) {
    const int width = start + p;
    Eigen::MatrixXcd rhs = Eigen::MatrixXcd::Zero(p, width);
    rhs.rightCols(p).setIdentity();
    if (start > 0)
      multiply_add(-1.0, to_p.block(start, 0, p, start), inverse.topLeftCorner(start, start), false,
                   rhs.leftCols(start));
    Eigen::MatrixXcd diagonal = to_p.block(start, start, p, p);
    solve_in_place(diagonal, rhs);
    inverse.block(start, 0, p, width) = rhs;
  }
  return inverse;
}

// Per-thread cache of the far parts (a few strips x rungs).
std::shared_ptr<FarParts> far_parts(const CascadeGeometry& g, const Resolution& res) {
  struct Entry {
    std::array<double, 7> key;
    std::shared_ptr<FarParts> value;
  };
  thread_local std::vector<Entry> cache;
  // Everything the sample points and the pole-free contour depend on.
  const std::array<double, 7> key = {
      g.mach, g.k, g.e, g.d, res.far_decay, double(res.contour_nodes), double(res.share_contour)};
  for (const Entry& e : cache)
    if (e.key == key) return e.value;
  auto value = std::make_shared<FarParts>();
  far_kernel_samples(far_kernel_points(g, res), *value);
  constexpr std::size_t kEntries = 8;
  if (cache.size() >= kEntries) cache.erase(cache.begin());
  cache.push_back({key, value});
  return value;
}

std::shared_ptr<SigmaFree> build_sigma_free(const CascadeGeometry& g, const Resolution& res,
                                            bool isolated) {
  const double h = scaled_panel_length(g, res.max_panel_length);
  const bool contour = res.image_sum == ImageSum::contour;
  // Windowed: images 1..N-1; contour: images 1..Q0 in full, the rest on the contour.
  const int n_img = isolated ? 0 : (contour ? first_far_image(g, res) : res.images);
  // Sheet -q is needed on blade 0 up to x = 2 + q delta_minus.
  const int deepest = contour ? n_img - 1 : n_img;
  const double wake_end = isolated ? 2.0 : 2.0 + deepest * g.delta_minus + 1e-9;
  auto out = std::make_shared<SigmaFree>(
      Mesh(isolated ? std::vector<double>{0.0, 2.0} : breakpoints(g, 1e-9), h, wake_end,
           res.nodes_per_panel));
  const Mesh& mesh = out->mesh;
  const int nb = mesh.n_blade(), nt = mesh.n_total();
  // (The windowed image sum, a check in the tests only, needs long wakes.)
  if (contour && (nb > SupersonicCascade::kMaxBladeNodes || nt > SupersonicCascade::kMaxMeshNodes))
    throw ConvergenceError("adamczyk_goldstein: the discretisation would need " +
                           std::to_string(nb) + " blade and " + std::to_string(nt) +
                           " blade + wake nodes, beyond the caps of " +
                           std::to_string(SupersonicCascade::kMaxBladeNodes) + " and " +
                           std::to_string(SupersonicCascade::kMaxMeshNodes) +
                           " (high reduced frequency near M = 1, or a very wide gap)");
  const int p = mesh.p();
  out->to_p = pressure_matrix(g, mesh);
  if (isolated) return out;
  out->from_p = block_lower_inverse(out->to_p, p);
  if (contour) {
    out->far = far_parts(g, res);
    node_pairs(mesh, *out);
  }

  // Wake: a_j + int_0^{x_j} a H(x_j - xi) dxi = 0, marched panel by panel.
  Eigen::MatrixXcd all(nt, nb);  // node values in terms of blade unknowns
  all.setZero();
  all.topRows(nb).setIdentity();
  const auto& panels = mesh.panels();
  const GaussRule& rule = mesh.rule();
  std::vector<Complex> phase_in(nt);  // w_i e^{i nu x_i}
  std::vector<double> radius(nt);
  std::vector<Complex> kernel(nt);
  for (int i = 0; i < nt; ++i) phase_in[i] = mesh.w(i) * unit_phase(g.nu * mesh.x(i));
  for (std::size_t pi = mesh.n_blade_panels(); pi < panels.size(); ++pi) {
    const Panel& pn = panels[pi];
    const int first = pn.first;
    Eigen::MatrixXcd c = Eigen::MatrixXcd::Identity(p, p);
    Eigen::MatrixXcd b(p, first);
    double lag[kMaxNodes];
    for (int j = 0; j < p; ++j) {
      const double xj = mesh.x(first + j);
      const Complex phase_out = unit_phase(-g.nu * xj);
      for (int i = 0; i < first; ++i) radius[i] = xj - mesh.x(i);
      kernel_h0_many(g, radius.data(), kernel.data(), first);
      for (int i = 0; i < first; ++i) b(j, i) = phase_out * phase_in[i] * kernel[i];
      double t[kMaxNodes];
      Complex h[kMaxNodes];
      partial_panel_kernel(g, rule, p, pn.a, xj, t, h);
      for (int m = 0; m < p; ++m) {
        const Complex v = 0.5 * (xj - pn.a) * rule.w[m] * h[m];
        mesh.lagrange(static_cast<int>(pi), t[m], lag);
        for (int k = 0; k < p; ++k) c(j, k) += v * lag[k];
      }
    }
    // The blade rows of `all` are the identity: only the wake rows multiply.
    Eigen::MatrixXcd rhs = -b.leftCols(nb);
    if (first > nb)
      multiply_add(-1.0, b.rightCols(first - nb), all.middleRows(nb, first - nb), true, rhs);
    solve_in_place(c, rhs);
    all.middleRows(first, p) = rhs;
  }

  // Downwash induced on blade 0 by all other sheets. The integral term's
  // phase e^{-i nu (X - xi)} is split so the inner loop is real Bessel work.
  std::vector<Complex> node_phase(nt);
  for (int j = 0; j < nt; ++j) node_phase[j] = mesh.w(j) * unit_phase(g.nu * mesh.x(j));
  // One matrix per image n (downwash on blade 0 per unit blade downwash),
  // without its phase e^{i n sigma}: blades above (n > 0) while their
  // reflected waves reach the chord, blades below down to -(n_img - 1).
  int n_above = 0;
  while (2.0 - (n_above + 1) * g.delta_plus > 0.0) ++n_above;
  std::vector<int> image_ids;
  for (int n = 1; n <= n_above; ++n) image_ids.push_back(n);
  for (int q = 1; q < n_img; ++q) image_ids.push_back(-q);
  // Node values of the sheet downwash per unit blade pressure.
  out->response.resize(nt, nb);
  out->response.topRows(nb) = out->from_p;
  if (nt > nb)
    multiply_block_lower(all.bottomRows(nt - nb), out->from_p, p,
                         out->response.bottomRows(nt - nb));
  Row row = Row::Zero(nt);
  std::vector<double> bessel_z(nt), bessel_j1(nt);
  for (int n : image_ids) {
    // Only nodes up to x = 2 - n e - beta |n| d (the trailing edge's upstream
    // Mach line) are reached.
    const double reach = 2.0 - n * g.e - g.beta * std::abs(n) * g.d;
    const int cols = std::min(nt, mesh.panels()[mesh.find_panel(reach)].first + p);
    // Filled row by row (contiguous), stored column-major for the products.
    Eigen::Matrix<Complex, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> inter(nb, cols);
    for (int i = 0; i < nb; ++i) {
      row.head(cols).setZero();
      const double xi = mesh.x(i);
      auto add_image = [&](Complex weight) {
        const double y = std::abs(n) * g.d;
        const double big_x = xi - n * g.e;
        const double u = big_x - g.beta * y;
        if (u <= 0.0) return;
        add_point(mesh, row, u, weight * unit_phase(-g.nu * g.beta * y));
        if (g.lambda <= 0.0) return;
        const double by = g.beta * y;
        const Complex factor = weight * (-g.lambda * g.lambda * by) * unit_phase(-g.nu * big_x);
        const int last = mesh.find_panel(u);
        const int full_end = mesh.panels()[last].first;
        // Raw pointers: the loops vectorise (through the vectors they would not).
        const double* __restrict node_x = mesh.x_data();
        double* __restrict z = bessel_z.data();
        double* __restrict j1 = bessel_j1.data();
        const double lambda = g.lambda;
        for (int j = 0; j < full_end; ++j) {
          const double du = u - node_x[j];
          z[j] = lambda * std::sqrt(du * (du + 2.0 * by));
        }
        bessel_j1_many(z, j1, full_end);
        const Complex* __restrict phase = node_phase.data();
        Complex* __restrict out = row.data();
        for (int j = 0; j < full_end; ++j) out[j] += factor * phase[j] * j1_over_z(z[j], j1[j]);
        const Panel& pn = mesh.panels()[last];
        const double ub = std::min(u, pn.b);
        if (ub <= pn.a) return;
        double lag[kMaxNodes];
        double t[kMaxNodes], zt[kMaxNodes], j1t[kMaxNodes];
        for (int m = 0; m < p; ++m) {
          t[m] = 0.5 * (pn.a + ub) + 0.5 * (ub - pn.a) * rule.t[m];
          const double du = u - t[m];
          zt[m] = g.lambda * std::sqrt(du * (du + 2.0 * by));
        }
        bessel_j1_many(zt, j1t, p);
        for (int m = 0; m < p; ++m) {
          const Complex v = factor * (0.5 * (ub - pn.a) * rule.w[m]) * unit_phase(g.nu * t[m]) *
                            j1_over_z(zt[m], j1t[m]);
          mesh.lagrange(last, t[m], lag);
          for (int k = 0; k < p; ++k) row[pn.first + k] += v * lag[k];
        }
      };
      add_image(1.0);
      inter.row(i) = row.head(cols);
    }
    out->images.push_back({n, Eigen::MatrixXcd(inter), {}});
  }
  return out;
}

// Small per-thread cache of the phase-free parts (the framework evaluates all
// phases of a strip, at each rung of the ladder, on whichever thread).
std::shared_ptr<SigmaFree> sigma_free(const CascadeGeometry& g, const Resolution& res,
                                      bool isolated) {
  struct Entry {
    std::array<double, 12> key;
    std::shared_ptr<SigmaFree> value;
  };
  thread_local std::vector<Entry> cache;
  // Everything the cached parts depend on (the contour nodes and sharing
  // too: the shared contour is part of them).
  const std::array<double, 12> key = {g.mach,
                                      g.k,
                                      g.e,
                                      g.d,
                                      double(res.nodes_per_panel),
                                      res.max_panel_length,
                                      double(res.image_sum == ImageSum::contour),
                                      double(res.images),
                                      res.far_decay,
                                      double(res.contour_nodes),
                                      double(res.share_contour),
                                      double(isolated)};
  for (const Entry& e : cache)
    if (e.key == key) return e.value;
  auto value = build_sigma_free(g, res, isolated);
  constexpr std::size_t kEntries = 8;
  if (cache.size() >= kEntries) cache.erase(cache.begin());
  cache.push_back({key, value});
  return value;
}

// K_far(r_c) at the far parts' sample points for the phase g.sigma: from the
// pole-free contour (with one closed-form term per cascade pole where they
// are needed), or from the phase's own contour.
Eigen::VectorXcd far_kernel_at_samples(const CascadeGeometry& g, const Resolution& res,
                                       FarParts& far) {
  const std::vector<double>& rc = far.far_r;
  const int nc = static_cast<int>(rc.size());
  const std::vector<Complex> poles = cascade_poles(g);
  const bool corrected = g.lambda <= kCorrectedLambda;
  if (res.share_contour && !far.generic)
    far.generic = far_contour(g, res, {}, corrected ? kSharedEpsFraction : 0.5);
  std::vector<Complex> weights;
  Eigen::VectorXcd kc(nc);
  std::vector<Complex> correction;
  const bool serves = res.share_contour && generic_contour_serves(g, *far.generic, poles);
  if (serves ||
      (res.share_contour && corrected && pole_corrections(g, *far.generic, poles, correction))) {
    if (far.far_exp.size() == 0) far.far_exp = exponential_table(*far.generic, rc);
    phase_weights(*far.generic, g.sigma, weights);
    numerics::complex_multiply(nc, 1, static_cast<int>(weights.size()), 1.0, far.far_exp.data(), nc,
                               weights.data(), static_cast<int>(weights.size()), false, kc.data(),
                               nc);
    if (!serves)
      for (std::size_t q = 0; q < poles.size(); ++q)
        for (int c = 0; c < nc; ++c) kc[c] += correction[q] * exp_finite(poles[q] * rc[c]);
  } else {
    const FarContour own = far_contour(g, res, poles);
    phase_weights(own, g.sigma, weights);
    kc = exponential_sums(own, weights, rc);
  }
  return kc;
}

struct Discrete {
  std::shared_ptr<SigmaFree> parts;
  Eigen::VectorXcd p_plunge, p_pitch;  // own upper-surface pressure at the blade nodes
};

Discrete solve(const CascadeGeometry& g, const Resolution& res, bool isolated) {
  const auto parts = sigma_free(g, res, isolated);
  const Mesh& mesh = parts->mesh;
  const Eigen::MatrixXcd& to_p = parts->to_p;
  const int nb = mesh.n_blade();
  Eigen::VectorXcd w_plunge(nb), w_pitch(nb);
  for (int i = 0; i < nb; ++i) {
    w_plunge[i] = Complex(0.0, -g.k);
    w_pitch[i] = Complex(-1.0, -g.k * (mesh.x(i) - g.pivot_x));
  }
  if (isolated) return {parts, to_p * w_plunge, to_p * w_pitch};

  const bool contour = res.image_sum == ImageSum::contour;
  std::vector<double> win;
  if (!contour) win = window_weights(res.images, image_margin(g));
  Eigen::MatrixXcd system = parts->from_p;
  auto phase = [&](int n) {
    const double weight = (n < 0 && !contour) ? win[-n] : 1.0;
    return weight * unit_phase(n * g.sigma);
  };
  // The per-image products T_n = rows_n x response (made at a strip's first
  // phase, once per strip) make each phase a sum of nb x nb matrices. Every
  // phase takes this same route, so that a case's bits do not depend on
  // which phases a thread computed before it. The windowed image sum (a
  // check in the tests, with a hundred images and long wakes) takes the
  // other route for every phase: the phased rows times the response.
  if (contour) {
    for (auto& image : parts->images) {
      if (image.influence.size() == 0) {
        multiply_staircase(image.rows, parts->response.topRows(image.rows.cols()), image.influence);
      }
      add_scaled(system, phase(image.n), image.influence);
    }
  } else {
    Eigen::MatrixXcd rows = Eigen::MatrixXcd::Zero(nb, parts->response.rows());
    for (const auto& image : parts->images) add_scaled(rows, phase(image.n), image.rows);
    multiply_add(1.0, rows, parts->response, true, system);
  }
  if (contour) {
    // The far kernel K_far(r), r = x - xi in [-2, 2], is analytic there (the
    // far images' Mach lines strike upstream of r = -2 - rate): sampled at
    // Chebyshev points, interpolated to the node pairs by the cached weights.
    FarParts& far = *parts->far;
    if (!far.has_last || far.last_sigma != g.sigma) {
      far.last_kc = far_kernel_at_samples(g, res, far);
      far.last_sigma = g.sigma;
      far.has_last = true;
    }
    const Eigen::VectorXcd& kc = far.last_kc;
    far_kernel_by_series(*parts, mesh, kc, system);
  }
  Eigen::MatrixXcd rhs(nb, 2);
  rhs.col(0) = w_plunge;
  rhs.col(1) = w_pitch;
  solve_in_place(system, rhs);
  return {parts, rhs.col(0), rhs.col(1)};
}

AeroCoefficients loads(const CascadeGeometry& g, const Discrete& s) {
  // Delta p = p_lower - p_upper = -2 p (the other sheets' fields are
  // continuous across blade 0); Gauss quadrature on the blade panels.
  Complex lift_h(0.0, 0.0), lift_a(0.0, 0.0), mom_h(0.0, 0.0), mom_a(0.0, 0.0);
  const Mesh& mesh = s.parts->mesh;
  for (int i = 0; i < mesh.n_blade(); ++i) {
    const double w = -2.0 * mesh.w(i), arm = g.pivot_x - mesh.x(i);
    lift_h += w * s.p_plunge[i];
    lift_a += w * s.p_pitch[i];
    mom_h += w * arm * s.p_plunge[i];
    mom_a += w * arm * s.p_pitch[i];
  }
  const double scale = kPi * g.k * g.k;
  AeroCoefficients out;
  out.l_hh = -lift_h / scale;
  out.l_ha = -lift_a / scale;
  out.l_ah = mom_h / scale;
  out.l_aa = mom_a / scale;
  return out;
}

}  // namespace

AeroCoefficients coefficients_at(const CascadeGeometry& g, const Resolution& res, bool isolated) {
  return loads(g, solve(g, res, isolated));
}

}  // namespace astromic::supersonic::detail
