// Cascade solvers against closed forms (one DOF per blade), against an
// independent blade-coordinate formulation solved in the test, against the
// uncoupled blades in vacuo, and against each other where several apply.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <astromic/errors.hpp>
#include <numbers>
#include <string>

#include "cascade_solvers.hpp"
#include "test_support.hpp"

namespace astromic::cascade_solvers {
namespace {

using astromic::test::gammas;
using astromic::test::make_problem;
using astromic::test::set_distance;
using astromic::test::Shape;
using eigen::GeneralizedMethod;
using Complex = std::complex<double>;

constexpr double kTolerance = kDefaultSymmetryTolerance;
constexpr GeneralizedMethod kMethods[] = {
    GeneralizedMethod::lapack_zggev, GeneralizedMethod::eigen_standard,
    GeneralizedMethod::lapack_standard, GeneralizedMethod::automatic};

class CascadeAllMethods : public ::testing::TestWithParam<GeneralizedMethod> {};
INSTANTIATE_TEST_SUITE_P(Methods, CascadeAllMethods, ::testing::ValuesIn(kMethods),
                         [](const auto& info) {
                           return std::string(eigen::to_string(info.param));
                         });

Complex wave_phase(int r, int s, int n) {
  return std::polar(1.0, 2.0 * std::numbers::pi * r * s / n);
}

// Blade-coordinate pencil written out from the definitions, independently of
// the solvers' wave-coordinate assembly:
//   K q / omega0^2 = gamma (M + Aphys) q,
//   Aphys_{s s'} = (1/N) sum_r e^{i beta_r (s - s')} A_r.
struct BladePencil {
  Eigen::MatrixXcd stiffness;
  Eigen::MatrixXcd mass;
};
BladePencil blade_pencil(const CascadeProblem& p) {
  const int n_blades = p.blade_count;
  const int n = static_cast<int>(p.mass[0].rows());
  const double w2 = p.reference_frequency_rad_s * p.reference_frequency_rad_s;
  BladePencil b{Eigen::MatrixXcd::Zero(n_blades * n, n_blades * n),
                Eigen::MatrixXcd::Zero(n_blades * n, n_blades * n)};
  for (int s = 0; s < n_blades; ++s) {
    b.stiffness.block(s * n, s * n, n, n) = p.stiffness[s] / w2;
    b.mass.block(s * n, s * n, n, n) = p.mass[s].cast<Complex>();
    for (int sp = 0; sp < n_blades; ++sp) {
      Eigen::MatrixXcd coupling = Eigen::MatrixXcd::Zero(n, n);
      for (int r = 0; r < n_blades; ++r) coupling += wave_phase(r, s - sp, n_blades) * p.aero[r];
      b.mass.block(s * n, sp * n, n, n) += coupling / static_cast<double>(n_blades);
    }
  }
  return b;
}

std::vector<Complex> blade_pencil_eigenvalues(const CascadeProblem& p) {
  const BladePencil b = blade_pencil(p);
  const Eigen::MatrixXcd reduced = b.mass.fullPivLu().solve(b.stiffness);
  const Eigen::ComplexEigenSolver<Eigen::MatrixXcd> solver(reduced, false);
  EXPECT_EQ(solver.info(), Eigen::Success);
  return astromic::test::to_vector(solver.eigenvalues());
}

TEST_P(CascadeAllMethods, OneDofTunedCascadeMatchesClosedForm) {
  // n = 1: gamma_r = k / (omega0^2 (m + a_r)).
  CascadeProblem p = make_problem(Shape::tuned, 9, 1, 17);
  std::vector<Complex> expected;
  const double w2 = p.reference_frequency_rad_s * p.reference_frequency_rad_s;
  for (int r = 0; r < 9; ++r) {
    expected.push_back(p.stiffness[0](0, 0) / (w2 * (p.mass[0](0, 0) + p.aero[r](0, 0))));
  }
  for (const auto& solver :
       {solve_tuned(p, GetParam(), kTolerance), solve_general(p, GetParam())}) {
    EXPECT_LT(set_distance(gammas(solver), expected), 1e-13);
  }
}

TEST_P(CascadeAllMethods, OneDofAlternateCascadeMatchesQuadraticFormula) {
  // n = 1, pair (r, r + N/2): det([kb - g(mb + a), dk - g dm; dk - g dm, kb - g(mb + c)]) = 0,
  // i.e. g^2 [(mb + a)(mb + c) - dm^2] - g [kb(2 mb + a + c) - 2 dk dm] + kb^2 - dk^2 = 0.
  const int n_blades = 10;
  CascadeProblem p = make_problem(Shape::alternate, n_blades, 1, 23);
  const double w2 = p.reference_frequency_rad_s * p.reference_frequency_rad_s;
  const Complex kb = 0.5 * (p.stiffness[0](0, 0) + p.stiffness[1](0, 0)) / w2;
  const Complex dk = 0.5 * (p.stiffness[0](0, 0) - p.stiffness[1](0, 0)) / w2;
  const double mb = 0.5 * (p.mass[0](0, 0) + p.mass[1](0, 0));
  const double dm = 0.5 * (p.mass[0](0, 0) - p.mass[1](0, 0));
  std::vector<Complex> expected;
  for (int r = 0; r < n_blades / 2; ++r) {
    const Complex a = p.aero[r](0, 0);
    const Complex c = p.aero[r + n_blades / 2](0, 0);
    const Complex qa = (mb + a) * (mb + c) - dm * dm;
    const Complex qb = -(kb * (2.0 * mb + a + c) - 2.0 * dk * dm);
    const Complex qc = kb * kb - dk * dk;
    const Complex root = std::sqrt(qb * qb - 4.0 * qa * qc);
    expected.push_back((-qb + root) / (2.0 * qa));
    expected.push_back((-qb - root) / (2.0 * qa));
  }
  EXPECT_LT(set_distance(gammas(solve_alternate(p, GetParam(), kTolerance)), expected), 1e-12);
  EXPECT_LT(set_distance(gammas(solve_general(p, GetParam())), expected), 1e-12);
}

TEST_P(CascadeAllMethods, TunedAlternateAndGeneralAgreeOnATunedCascade) {
  const CascadeProblem p = make_problem(Shape::tuned, 8, 3, 31);
  const auto tuned = solve_tuned(p, GetParam(), kTolerance);
  const auto alternate = solve_alternate(p, GetParam(), kTolerance);
  const auto general = solve_general(p, GetParam());
  ASSERT_EQ(tuned.size(), 24u);
  EXPECT_LT(set_distance(gammas(alternate), gammas(tuned)), 1e-12);
  EXPECT_LT(set_distance(gammas(general), gammas(tuned)), 1e-12);
  EXPECT_LT(set_distance(gammas(general), blade_pencil_eigenvalues(p)), 1e-11);
  // Distinct eigenvalues: equal after the documented normalisation.
  for (std::size_t j = 0; j < tuned.size(); ++j) {
    ASSERT_LT(std::abs(general[j].gamma - tuned[j].gamma), 1e-10 * std::abs(tuned[j].gamma));
    EXPECT_LT((general[j].wave_coordinates - tuned[j].wave_coordinates).norm(), 1e-9) << j;
    EXPECT_LT((alternate[j].wave_coordinates - tuned[j].wave_coordinates).norm(), 1e-9) << j;
  }
}

TEST_P(CascadeAllMethods, AlternateAndGeneralAgreeOnAnAlternateCascade) {
  for (int n_blades : {2, 6, 28}) {
    const CascadeProblem p = make_problem(Shape::alternate, n_blades, n_blades == 28 ? 6 : 3, 37);
    const auto alternate = solve_alternate(p, GetParam(), kTolerance);
    const auto general = solve_general(p, GetParam());
    EXPECT_LT(set_distance(gammas(alternate), gammas(general)), 1e-11) << n_blades;
    EXPECT_LT(set_distance(gammas(general), blade_pencil_eigenvalues(p)), 1e-10) << n_blades;
    EXPECT_THROW(solve_tuned(p, GetParam(), kTolerance), DomainError);
  }
}

// wanted_phases: the tuned and alternate solvers return just the blocks
// holding the wanted phases, identical to those of the full solve.
TEST(CascadeSolvers, WantedPhasesSelectWholeBlocks) {
  struct Case {
    Shape shape;
    std::vector<int> wanted;
    std::size_t blocks;  // independent blocks returned
  };
  const int n_blades = 8, dof = 3;
  const Case cases[] = {{Shape::tuned, {5}, 1},
                        {Shape::tuned, {1, 6}, 2},
                        {Shape::alternate, {6}, 1},
                        {Shape::alternate, {2, 6}, 1},
                        {Shape::alternate, {0, 3}, 2}};
  for (const Case& c : cases) {
    CascadeProblem p = make_problem(c.shape, n_blades, dof, 51);
    const auto full = c.shape == Shape::tuned
                          ? solve_tuned(p, GeneralizedMethod::automatic, kTolerance)
                          : solve_alternate(p, GeneralizedMethod::automatic, kTolerance);
    p.wanted_phases = c.wanted;
    const auto some = c.shape == Shape::tuned
                          ? solve_tuned(p, GeneralizedMethod::automatic, kTolerance)
                          : solve_alternate(p, GeneralizedMethod::automatic, kTolerance);
    const std::size_t per_block = c.shape == Shape::tuned ? dof : 2 * dof;
    ASSERT_EQ(some.size(), c.blocks * per_block);
    for (const auto& pair : some) {
      // Its wave coordinates live on wanted phases (or their alternate partners).
      bool on_wanted = false;
      for (int r : c.wanted) {
        const int partner = (r + n_blades / 2) % n_blades;
        double energy = pair.wave_coordinates.segment(r * dof, dof).squaredNorm();
        if (c.shape == Shape::alternate)
          energy += pair.wave_coordinates.segment(partner * dof, dof).squaredNorm();
        on_wanted = on_wanted || energy > 1.0 - 1e-12;
      }
      EXPECT_TRUE(on_wanted);
      double best = 1e300;
      for (const auto& f : full) best = std::min(best, std::abs(f.gamma - pair.gamma));
      EXPECT_LT(best, 1e-12 * std::abs(pair.gamma));
    }
    p.wanted_phases = {n_blades};
    EXPECT_THROW(c.shape == Shape::tuned
                     ? solve_tuned(p, GeneralizedMethod::automatic, kTolerance)
                     : solve_alternate(p, GeneralizedMethod::automatic, kTolerance),
                 ParameterError);
  }
}

TEST_P(CascadeAllMethods, GeneralMatchesTheBladeCoordinatePencil) {
  const CascadeProblem p = make_problem(Shape::general, 7, 4, 41);
  const auto general = solve_general(p, GetParam());
  ASSERT_EQ(general.size(), 28u);
  EXPECT_LT(set_distance(gammas(general), blade_pencil_eigenvalues(p)), 1e-11);
  const BladePencil b = blade_pencil(p);
  for (const auto& pair : general) {
    EXPECT_LT(eigen::relative_residual(b.stiffness, b.mass, pair.gamma, pair.blade_coordinates),
              1e-12);
  }
}

TEST(CascadeSolvers, MistunedCascadeInVacuoIsUncoupledBlades) {
  // A = 0 and real symmetric K_s, M_s: the blades decouple and each gives the
  // real eigenvalues of its own symmetric-definite problem.
  const int n_blades = 5;
  const int n = 3;
  astromic::test::RandomMatrices random(55);
  CascadeProblem p;
  p.blade_count = n_blades;
  p.reference_frequency_rad_s = 900.0;
  std::vector<Complex> expected;
  for (int s = 0; s < n_blades; ++s) {
    const Eigen::MatrixXd k = random.spd(n, 2.0) * 900.0 * 900.0;
    const Eigen::MatrixXd m = random.spd(n);
    p.stiffness.push_back(k.cast<Complex>());
    p.mass.push_back(m);
    p.aero.push_back(Eigen::MatrixXcd::Zero(n, n));
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> blade(k / (900.0 * 900.0), m);
    for (int j = 0; j < n; ++j) expected.push_back(blade.eigenvalues()(j));
  }
  for (GeneralizedMethod method : kMethods) {
    const auto general = solve_general(p, method);
    EXPECT_LT(set_distance(gammas(general), expected), 1e-12);
    for (const auto& pair : general) EXPECT_LT(std::abs(pair.gamma.imag()), 1e-12);
  }
}

TEST(CascadeSolvers, TunedCascadeInVacuoRepeatsTheBladeSpectrumNTimes) {
  CascadeProblem p = make_problem(Shape::tuned, 6, 3, 61, /*with_aero=*/false);
  for (auto& k : p.stiffness) k = k.real().cast<Complex>();
  const double w2 = p.reference_frequency_rad_s * p.reference_frequency_rad_s;
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> blade(p.stiffness[0].real() / w2,
                                                                        p.mass[0]);
  std::vector<Complex> expected;
  for (int s = 0; s < 6; ++s)
    for (int j = 0; j < 3; ++j) expected.push_back(blade.eigenvalues()(j));
  EXPECT_LT(
      set_distance(gammas(solve_tuned(p, GeneralizedMethod::lapack_zggev, kTolerance)), expected),
      1e-13);
  EXPECT_LT(set_distance(gammas(solve_general(p, GeneralizedMethod::lapack_zggev)), expected),
            1e-12);
}

TEST_P(CascadeAllMethods, TunedEigenvectorsArePureSingleWaves) {
  const int n_blades = 8;
  const int n = 3;
  const CascadeProblem p = make_problem(Shape::tuned, n_blades, n, 71);
  for (const auto& pairs : {solve_tuned(p, GetParam(), kTolerance), solve_general(p, GetParam())}) {
    for (const auto& pair : pairs) {
      int dominant = 0;
      double dominant_norm = 0.0;
      for (int r = 0; r < n_blades; ++r) {
        const double norm = pair.wave_coordinates.segment(r * n, n).norm();
        if (norm > dominant_norm) dominant_norm = norm, dominant = r;
      }
      EXPECT_NEAR(dominant_norm, 1.0, 1e-10);
      // q_s = e^{i beta_r s} q_0: every blade has the same shape, phase-shifted.
      const Eigen::VectorXcd q0 = pair.blade_coordinates.head(n);
      for (int s = 0; s < n_blades; ++s) {
        EXPECT_LT(
            (pair.blade_coordinates.segment(s * n, n) - wave_phase(dominant, s, n_blades) * q0)
                .norm(),
            1e-10);
      }
    }
  }
}

TEST(CascadeSolvers, EigenpairsAreNormalisedSortedAndBladeCoordinatesAreEY) {
  const int n_blades = 6;
  const int n = 2;
  const CascadeProblem p = make_problem(Shape::general, n_blades, n, 81);
  const auto pairs = solve_general(p, GeneralizedMethod::lapack_zggev);
  for (std::size_t j = 0; j < pairs.size(); ++j) {
    const auto& y = pairs[j].wave_coordinates;
    EXPECT_NEAR(y.norm(), 1.0, 1e-14);
    Eigen::Index largest = 0;
    y.cwiseAbs().maxCoeff(&largest);
    EXPECT_EQ(y(largest).imag(), 0.0);
    EXPECT_GT(y(largest).real(), 0.0);
    Eigen::VectorXcd q = Eigen::VectorXcd::Zero(n_blades * n);
    for (int s = 0; s < n_blades; ++s)
      for (int r = 0; r < n_blades; ++r)
        q.segment(s * n, n) += wave_phase(r, s, n_blades) * y.segment(r * n, n);
    EXPECT_LT((pairs[j].blade_coordinates - q).norm(), 1e-13);
    EXPECT_NEAR(pairs[j].blade_coordinates.norm(), std::sqrt(n_blades), 1e-12);
    if (j > 0) {
      EXPECT_LE(pairs[j - 1].gamma.real(), pairs[j].gamma.real());
    }
  }
}

std::string domain_message(const std::function<void()>& call) {
  try {
    call();
  } catch (const DomainError& error) {
    return error.what();
  }
  ADD_FAILURE() << "expected DomainError";
  return {};
}

TEST(CascadeSolvers, AlternateRefusesAnOddBladeCountWithAClearMessage) {
  const CascadeProblem p = make_problem(Shape::general, 7, 2, 91);
  const std::string message =
      domain_message([&] { solve_alternate(p, GeneralizedMethod::lapack_zggev, kTolerance); });
  EXPECT_NE(message.find("even blade_count, got 7"), std::string::npos) << message;
}

TEST(CascadeSolvers, ReductionsRefuseMatricesWithoutTheirSymmetry) {
  const CascadeProblem p = make_problem(Shape::general, 6, 2, 92);
  const std::string alternate =
      domain_message([&] { solve_alternate(p, GeneralizedMethod::lapack_zggev, kTolerance); });
  EXPECT_NE(alternate.find("differs from blade 0"), std::string::npos) << alternate;
  const std::string tuned =
      domain_message([&] { solve_tuned(p, GeneralizedMethod::lapack_zggev, kTolerance); });
  EXPECT_NE(tuned.find("identical blades"), std::string::npos) << tuned;
  EXPECT_NE(tuned.find("blade 1"), std::string::npos) << tuned;
}

TEST_P(CascadeAllMethods, SingularMassIsAConvergenceErrorInEverySolver) {
  CascadeProblem p = make_problem(Shape::tuned, 4, 3, 93, /*with_aero=*/false);
  for (auto& m : p.mass) m.row(2).setZero(), m.col(2).setZero();
  EXPECT_THROW(solve_tuned(p, GetParam(), kTolerance), ConvergenceError);
  EXPECT_THROW(solve_alternate(p, GetParam(), kTolerance), ConvergenceError);
  EXPECT_THROW(solve_general(p, GetParam()), ConvergenceError);
  AutoCascadeSolver automatic(GetParam(), kTolerance);
  EXPECT_THROW(automatic.solve(p), ConvergenceError);
}

TEST(CascadeSolvers, MalformedProblemsAreParameterErrors) {
  CascadeProblem p = make_problem(Shape::general, 4, 2, 94);
  p.aero.pop_back();
  try {
    solve_general(p, GeneralizedMethod::lapack_zggev);
    FAIL() << "expected ParameterError";
  } catch (const ParameterError& error) {
    EXPECT_EQ(error.key(), "aero");
  }
  p = make_problem(Shape::general, 4, 2, 94);
  p.stiffness[2] = Eigen::MatrixXcd::Zero(3, 3);
  EXPECT_THROW(solve_general(p, GeneralizedMethod::lapack_zggev), ParameterError);
  p = make_problem(Shape::general, 4, 2, 94);
  p.reference_frequency_rad_s = 0.0;
  EXPECT_THROW(solve_general(p, GeneralizedMethod::lapack_zggev), ParameterError);
}

TEST(AutoSolver, ChoosesTheCheapestVerifiedSolver) {
  const CascadeProblem tuned = make_problem(Shape::tuned, 6, 2, 95);
  EXPECT_EQ(choose_exact_solver(tuned, kTolerance).symmetry, MistuningSymmetry::tuned);
  EXPECT_TRUE(choose_exact_solver(tuned, kTolerance).note.empty());

  const CascadeProblem alternate = make_problem(Shape::alternate, 6, 2, 96);
  EXPECT_EQ(choose_exact_solver(alternate, kTolerance).symmetry, MistuningSymmetry::alternate);

  CascadeProblem mislabelled = alternate;
  mislabelled.symmetry = MistuningSymmetry::tuned;
  const AutoSolverChoice fallback = choose_exact_solver(mislabelled, kTolerance);
  EXPECT_EQ(fallback.symmetry, MistuningSymmetry::alternate);
  EXPECT_NE(fallback.note.find("declared tuned"), std::string::npos) << fallback.note;

  CascadeProblem general = make_problem(Shape::general, 6, 2, 97);
  general.symmetry = MistuningSymmetry::alternate;
  const AutoSolverChoice to_general = choose_exact_solver(general, kTolerance);
  EXPECT_EQ(to_general.symmetry, MistuningSymmetry::general);
  EXPECT_NE(to_general.note.find("general_solver"), std::string::npos) << to_general.note;

  // A declared-general problem is solved in full even when it happens to be tuned.
  CascadeProblem declared_general = tuned;
  declared_general.symmetry = MistuningSymmetry::general;
  EXPECT_EQ(choose_exact_solver(declared_general, kTolerance).symmetry, MistuningSymmetry::general);
}

TEST(AutoSolver, MislabelledProblemGivesTheGeneralEigenvalues) {
  CascadeProblem p = make_problem(Shape::general, 6, 3, 98);
  p.symmetry = MistuningSymmetry::tuned;
  const AutoCascadeSolver automatic(GeneralizedMethod::lapack_zggev, kTolerance);
  EXPECT_LT(set_distance(gammas(automatic.solve(p)), blade_pencil_eigenvalues(p)), 1e-11);
}

TEST(PluginEntries, DescriptorsAndFactories) {
  struct Expected {
    const PluginEntry& entry;
    const char* name;
    bool has_tolerance;
  };
  const Expected all[] = {{tuned_solver_entry(), "tuned_solver", true},
                          {alternate_solver_entry(), "alternate_solver", true},
                          {general_solver_entry(), "general_solver", false},
                          {auto_solver_entry(), "auto_solver", true}};
  const CascadeProblem p = make_problem(Shape::tuned, 4, 2, 99);
  const auto reference = gammas(solve_general(p, GeneralizedMethod::lapack_zggev));
  for (const auto& e : all) {
    const PluginDescriptor& d = e.entry.descriptor;
    EXPECT_EQ(d.name, e.name);
    EXPECT_EQ(d.kind, PluginKind::solver);
    EXPECT_EQ(d.version, "1.0.0");
    EXPECT_FALSE(d.description.empty());
    ASSERT_EQ(d.parameters.size(), e.has_tolerance ? 2u : 1u);
    EXPECT_EQ(d.parameters[0].name, "method");
    EXPECT_EQ(std::get<std::string>(*d.parameters[0].default_value), "auto");
    EXPECT_EQ(
        d.parameters[0].choices,
        (std::vector<std::string>{"auto", "lapack_zggev", "eigen_standard", "lapack_standard"}));
    ParameterSet parameters;
    parameters.set("method", std::string("eigen_standard"));
    std::unique_ptr<Plugin> plugin(e.entry.create(parameters));
    ASSERT_NE(plugin, nullptr);
    EXPECT_EQ(plugin->kind(), PluginKind::solver);
    auto* solver = dynamic_cast<CascadeSolver*>(plugin.get());
    ASSERT_NE(solver, nullptr);
    EXPECT_TRUE(solver->supports(MistuningSymmetry::tuned));
    EXPECT_LT(set_distance(gammas(solver->solve(p)), reference), 1e-12) << e.name;
    ParameterSet bad;
    bad.set("method", std::string("power_iteration"));
    EXPECT_THROW(std::unique_ptr<Plugin>(e.entry.create(bad)), ParameterError);
  }
  EXPECT_FALSE(TunedCascadeSolver(GeneralizedMethod::lapack_zggev, kTolerance)
                   .supports(MistuningSymmetry::alternate));
  EXPECT_FALSE(AlternateCascadeSolver(GeneralizedMethod::lapack_zggev, kTolerance)
                   .supports(MistuningSymmetry::general));
  EXPECT_TRUE(
      GeneralCascadeSolver(GeneralizedMethod::lapack_zggev).supports(MistuningSymmetry::general));
}

}  // namespace
}  // namespace astromic::cascade_solvers
