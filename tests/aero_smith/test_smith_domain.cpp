// The domain of smith_subsonic near M = 1: every case inside it converges
// at the default options, and every case outside is refused by check() with
// the parameter and its range (so `astromic coefficients` exits 2) instead
// of throwing ConvergenceError. The sweep is a cheap version of the
// 30,000-case grid in docs/theory/smith-subsonic.md sec. 7, around the
// cases that used to fail (k 2, s/c 0.6, stagger 0, M 0.935-0.95, phases
// near cut-on) and along the limit k M / (1 - M) = 20.
#include <gtest/gtest.h>

#include <astromic/errors.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "smith_cascade.hpp"
#include "smith_plugin.hpp"
#include "test_support.hpp"

namespace {

using astromic::AeroCase;
using astromic::smith::SmithCascade;
using astromic::smith::SmithOptions;
using smith_test::make_case;

// The phases of a sweep point: generic ones and both sides of each cut-on angle.
std::vector<double> phases_of(const AeroCase& c) {
  std::vector<double> out = {0.0, 0.5 * smith_test::kPi, smith_test::kPi - 1e-3};
  for (double r : SmithCascade::resonant_ibpa_rad(c)) {
    out.push_back(r + 0.01);
    out.push_back(r - 0.002);
  }
  return out;
}

bool refused_with_range(const std::string& problem) {
  return problem.find("reduced_frequency") != std::string::npos &&
         problem.find("k M / (1 - M)") != std::string::npos &&
         problem.find("[0, 20]") != std::string::npos;
}

// The cases of the issue that threw ConvergenceError inside the old domain
// are now outside it: refused by check() with the range, DomainError from
// evaluate().
TEST(SmithDomain, FormerFailuresAreRefusedWithTheRange) {
  const SmithCascade cascade;
  for (double mach : {0.935, 0.94, 0.945, 0.95}) {
    AeroCase c = make_case(mach, 2.0, 0.6, 0.0, 0.0);
    for (double sigma : phases_of(c)) {
      c.ibpa_rad = sigma;
      const std::string problem = SmithCascade::check(c);
      EXPECT_TRUE(refused_with_range(problem))
          << "M=" << mach << " sigma=" << sigma << ": " << problem;
      EXPECT_THROW(cascade.evaluate(c), astromic::DomainError) << "M=" << mach;
    }
  }
  const AeroCase issue = make_case(0.95, 1.86, 1.53, 22.9, 1.1);
  EXPECT_TRUE(refused_with_range(SmithCascade::check(issue))) << SmithCascade::check(issue);
  // The limit is k M / (1 - M) <= 20 exactly: at M 0.95, k = 20 * 0.05 / 0.95.
  EXPECT_TRUE(SmithCascade::check(make_case(0.95, 0.999 * 20.0 / 19.0, 0.6, 0.0, 0.3)).empty());
  EXPECT_FALSE(SmithCascade::check(make_case(0.95, 1.001 * 20.0 / 19.0, 0.6, 0.0, 0.3)).empty());
}

// A few hundred cases around the former failures and along the limit: each
// is refused with the range or converges within its tolerance.
TEST(SmithDomain, EveryCaseInsideTheDomainConverges) {
  const SmithCascade cascade;
  int converged = 0, refused = 0;
  for (double mach : {0.90, 0.92, 0.935, 0.945, 0.95, 0.96, 0.98, 0.99}) {
    // Just inside the limit, and the former failures' k where that is inside.
    const double k_limit = 0.999 * 20.0 * (1.0 - mach) / mach;
    for (double k : {k_limit, 2.0}) {
      for (double gap : {0.5, 0.6, 1.0}) {
        for (double stagger : {0.0, 30.0}) {
          AeroCase c = make_case(mach, k, gap, stagger, 0.0);
          for (double sigma : phases_of(c)) {
            c.ibpa_rad = sigma;
            const std::string problem = SmithCascade::check(c);
            if (!problem.empty()) {
              EXPECT_TRUE(refused_with_range(problem) ||
                          problem.find("image distance") != std::string::npos)
                  << problem;
              ++refused;
              continue;
            }
            astromic::AeroCoefficients a;
            ASSERT_NO_THROW(a = cascade.evaluate(c))
                << "M=" << mach << " k=" << k << " s/c=" << gap << " stagger=" << stagger
                << " sigma=" << sigma;
            const double scale = smith_test::max_abs(smith_test::from(a));
            EXPECT_LE(a.error_estimate, 1e-6 * scale * 1.0000001);
            ++converged;
          }
        }
      }
    }
  }
  EXPECT_GT(converged, 150);
  EXPECT_GT(refused, 50);
}

// Convergence at the limit, checked against a solution at a 100x tighter
// tolerance: the default result is within its own error estimate of it.
TEST(SmithDomain, AtTheLimitTheErrorEstimateBoundsTheTrueError) {
  const SmithCascade cascade;
  SmithOptions tight_options;
  tight_options.tolerance = 1e-8;
  const SmithCascade tight(tight_options);
  for (double mach : {0.92, 0.95, 0.98}) {
    const double k = 0.999 * 20.0 * (1.0 - mach) / mach;
    AeroCase c = make_case(mach, k, 0.6, 0.0, 0.0);
    const std::vector<double> sigmas = phases_of(c);
    for (double sigma : {sigmas[1], sigmas[3]}) {
      c.ibpa_rad = sigma;
      const auto a = cascade.evaluate(c);
      const auto reference = tight.evaluate(c);
      EXPECT_LT(smith_test::max_diff(smith_test::from(a), smith_test::from(reference)),
                a.error_estimate)
          << "M=" << mach << " sigma=" << sigma;
    }
  }
}

TEST(SmithDomain, DescribeStatesTheLimit) {
  const std::string description = astromic::smith::smith_subsonic_entry().descriptor.description;
  EXPECT_NE(description.find("k M / (1 - M) <= 20"), std::string::npos) << description;
}

}  // namespace
