#include "kinescape/analytic/exobase.hpp"

#include <doctest/doctest.h>

#include <boost/math/tools/roots.hpp>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "kinescape/analytic/barometric.hpp"
#include "kinescape/error.hpp"

namespace ka = kinescape::analytic;
using doctest::Approx;
using ka::ExobaseCriterion;
using kinescape::InputError;

namespace {

struct Profile {
  std::vector<double> r, n, T;
};

/// Samples n(r), T(r) on a uniform grid from 1 to r_max.
Profile sample(const std::function<double(double)>& n, const std::function<double(double)>& T, double r_max,
               double step) {
  Profile p;
  const auto count = static_cast<int>(std::lround((r_max - 1.0) / step));
  for (int k = 0; k <= count; ++k) {
    const double r = 1.0 + k * step;
    p.r.push_back(r);
    p.n.push_back(n(r));
    p.T.push_back(T(r));
  }
  return p;
}

ka::Exobase find(const Profile& p, double lambda0, double kn0, ExobaseCriterion c = ExobaseCriterion::automatic) {
  return ka::find_exobase(p.r, p.n, p.T, lambda0, kn0, c);
}

/// Root of f in [lo, hi] by TOMS 748 to full double precision.
double root(const std::function<double(double)>& f, double lo, double hi) {
  std::uintmax_t iterations = 200;
  const auto bracket = boost::math::tools::toms748_solve(f, lo, hi, boost::math::tools::eps_tolerance<double>(52),
                                                         iterations);
  return 0.5 * (bracket.first + bracket.second);
}

const auto isothermal = [](double) { return 1.0; };

}  // namespace

TEST_CASE("barometric lambda0 = 10, Kn0 = 1e-3: l = H where Kn0 e^(lambda0 (1 - 1/r)) = r^2/lambda0") {
  const double lambda0 = 10.0;
  const double kn0 = 1e-3;
  const auto n = [&](double r) { return ka::barometric_density(lambda0, r); };
  // log l - log H: negative at the source, positive at its minimum r = lambda0/2 (closer to the source
  // than the second crossing, where H outgrows l again).
  const auto gap = [&](double r) { return std::log(kn0) - std::log(n(r)) - std::log(r * r / lambda0); };
  REQUIRE(gap(1.0) < 0.0);
  REQUIRE(gap(lambda0 / 2.0) > 0.0);
  const double exact = root(gap, 1.0, lambda0 / 2.0);
  const Profile p = sample(n, isothermal, 40.0, 1e-3);
  for (const auto criterion : {ExobaseCriterion::automatic, ExobaseCriterion::scale_height}) {
    const ka::Exobase exo = find(p, lambda0, kn0, criterion);
    REQUIRE(exo.found);
    CHECK(exo.r == Approx(exact).epsilon(1e-6).scale(0));
    CHECK(exo.n == Approx(n(exact)).epsilon(1e-5).scale(0));
    CHECK(exo.T == Approx(1.0).epsilon(1e-15).scale(0));
    CHECK(exo.lambda == Approx(lambda0 / exact).epsilon(1e-6).scale(0));
    CHECK(exo.used == ExobaseCriterion::scale_height);
  }
}

TEST_CASE("a warming, exponentially thinning profile: the crossing and the interpolated n, T") {
  const double lambda0 = 8.0;
  const double kn0 = 2e-3;
  const auto n = [](double r) { return std::exp(-3.0 * (r - 1.0)); };
  const auto T = [](double r) { return 1.0 + 0.2 * (r - 1.0); };
  const auto gap = [&](double r) { return std::log(kn0 / n(r)) - std::log(T(r) * r * r / lambda0); };
  const double exact = root(gap, 1.0, 10.0);
  const ka::Exobase exo = find(sample(n, T, 20.0, 0.01), lambda0, kn0);
  REQUIRE(exo.found);
  CHECK(exo.r == Approx(exact).epsilon(1e-5).scale(0));
  CHECK(exo.n == Approx(n(exact)).epsilon(1e-4).scale(0));
  CHECK(exo.T == Approx(T(exact)).epsilon(1e-5).scale(0));
  CHECK(exo.lambda == Approx(lambda0 / (exact * T(exact))).epsilon(1e-5).scale(0));
  CHECK(exo.used == ExobaseCriterion::scale_height);
}

TEST_CASE("lambda0 = 0: the curvature criterion l = r on the collisionless density (1 - sqrt(1 - 1/r^2))/2") {
  const double kn0 = 0.02;
  const auto n = [](double r) { return 0.5 / (r * r) / (1.0 + std::sqrt(1.0 - 1.0 / (r * r))); };
  const double exact = root([&](double r) { return kn0 / n(r) - r; }, 1.0, 40.0);  // ~ 1/(4 kn0)
  const Profile p = sample(n, isothermal, 40.0, 0.01);
  for (const auto criterion : {ExobaseCriterion::automatic, ExobaseCriterion::curvature}) {
    const ka::Exobase exo = find(p, 0.0, kn0, criterion);
    REQUIRE(exo.found);
    CHECK(exo.r == Approx(exact).epsilon(1e-6).scale(0));
    CHECK(exo.lambda == 0.0);
    CHECK(exo.used == ExobaseCriterion::curvature);
  }
  // Without gravity the scale height is infinite: l = H is never met.
  const ka::Exobase none = find(p, 0.0, kn0, ExobaseCriterion::scale_height);
  CHECK_FALSE(none.found);
  CHECK(none.max_ratio == 0.0);
}

TEST_CASE("automatic takes the smaller length: curvature binds where the local lambda is below 1") {
  // n = r^-3, lambda0 = 0.5: l = Kn0 r^3 meets r at r = Kn0^-1/2 = 10, but meets H = 2 r^2 only at 2/Kn0 = 200.
  const double kn0 = 0.01;
  const Profile p = sample([](double r) { return 1.0 / (r * r * r); }, isothermal, 40.0, 0.005);
  const ka::Exobase exo = find(p, 0.5, kn0);
  REQUIRE(exo.found);
  CHECK(exo.r == Approx(10.0).epsilon(1e-6).scale(0));
  CHECK(exo.used == ExobaseCriterion::curvature);
  CHECK(exo.describe() == "r_exo = 10 R0 (l = r, lambda = 0.05)");
  CHECK_FALSE(find(p, 0.5, kn0, ExobaseCriterion::scale_height).found);
}

TEST_CASE("barometric lambda0 = 6, Kn0 = 1e-3 out to r = 40: neither l = H nor l = r is met") {
  const double lambda0 = 6.0;
  const double kn0 = 1e-3;
  const auto n = [&](double r) { return ka::barometric_density(lambda0, r); };
  // Independently, on a fine grid of the analytic profile: l/H peaks at r = lambda0/2 and l/r at
  // r = lambda0, both well below 1, so l < min(H, r) everywhere; the largest l/min(H, r) is l/H at r = 3.
  double largest = 0.0;
  double where = 0.0;
  double largest_l_over_H = 0.0;
  double largest_l_over_r = 0.0;
  for (double r = 1.0; r <= 40.0; r += 1e-4) {
    const double l = kn0 / n(r);
    const double H = r * r / lambda0;
    largest_l_over_H = std::max(largest_l_over_H, l / H);
    largest_l_over_r = std::max(largest_l_over_r, l / r);
    if (l / std::min(H, r) > largest) {
      largest = l / std::min(H, r);
      where = r;
    }
  }
  CHECK(largest_l_over_H < 0.04);
  CHECK(largest_l_over_r < 0.03);
  CHECK(where == Approx(lambda0 / 2.0).epsilon(1e-3).scale(0));
  const Profile p = sample(n, isothermal, 40.0, 0.01);
  const ka::Exobase exo = find(p, lambda0, kn0);
  CHECK_FALSE(exo.found);
  CHECK(exo.max_ratio == Approx(largest).epsilon(1e-6).scale(0));
  CHECK(exo.max_ratio_r == Approx(where).epsilon(1e-2).scale(0));
  CHECK(exo.describe() == "no exobase inside the domain (max l/min(H, r) = 0.0364 at r = 3)");
  CHECK_FALSE(find(p, lambda0, kn0, ExobaseCriterion::scale_height).found);
  CHECK_FALSE(find(p, lambda0, kn0, ExobaseCriterion::curvature).found);
}

TEST_CASE("a gas already thin at the first sample has its exobase there") {
  const Profile p = sample([](double r) { return ka::barometric_density(10.0, r); }, isothermal, 5.0, 0.1);
  const ka::Exobase exo = find(p, 10.0, 10.0);  // l = 10 > H = 0.1 at r = 1
  REQUIRE(exo.found);
  CHECK(exo.r == 1.0);
  CHECK(exo.n == 1.0);
  CHECK(exo.lambda == Approx(10.0).epsilon(1e-15).scale(0));
  CHECK(exo.describe() == "r_exo = 1 R0 (l = H, lambda = 10)");
}

TEST_CASE("bad exobase input is rejected") {
  const std::vector<double> r{1.0, 2.0, 3.0};
  const std::vector<double> n{1.0, 0.1, 0.01};
  const std::vector<double> T{1.0, 1.0, 1.0};
  CHECK_NOTHROW(ka::find_exobase(r, n, T, 5.0, 1e-3));
  CHECK_THROWS_WITH_AS(ka::find_exobase(r, std::vector<double>{1.0, 0.1}, T, 5.0, 1e-3),
                       "exobase profile sizes r = 3, n = 2, T = 3 are out of range (accepted: equal sizes, at least 2)",
                       InputError);
  CHECK_THROWS_AS(ka::find_exobase(std::vector<double>{1.0}, std::vector<double>{1.0}, std::vector<double>{1.0},
                                   5.0, 1e-3),
                  InputError);
  CHECK_THROWS_WITH_AS(ka::find_exobase(std::vector<double>{1.0, 2.0, 2.0}, n, T, 5.0, 1e-3),
                       "r[2] = 2 is out of range (accepted: r[2] > 2, finite)", InputError);
  CHECK_THROWS_AS(ka::find_exobase(std::vector<double>{1.0, 3.0, 2.0}, n, T, 5.0, 1e-3), InputError);
  CHECK_THROWS_AS(ka::find_exobase(std::vector<double>{0.0, 2.0, 3.0}, n, T, 5.0, 1e-3), InputError);
  CHECK_THROWS_WITH_AS(ka::find_exobase(r, std::vector<double>{1.0, 0.0, 0.01}, T, 5.0, 1e-3),
                       "n[1] = 0 is out of range (accepted: n[1] > 0, finite)", InputError);
  CHECK_THROWS_AS(ka::find_exobase(r, std::vector<double>{1.0, -0.1, 0.01}, T, 5.0, 1e-3), InputError);
  CHECK_THROWS_AS(
      ka::find_exobase(r, std::vector<double>{1.0, std::numeric_limits<double>::quiet_NaN(), 0.01}, T, 5.0, 1e-3),
      InputError);
  CHECK_THROWS_AS(ka::find_exobase(r, n, std::vector<double>{1.0, 0.0, 1.0}, 5.0, 1e-3), InputError);
  CHECK_THROWS_WITH_AS(ka::find_exobase(r, n, T, 5.0, 0.0), "kn0 = 0 is out of range (accepted: kn0 > 0, finite)",
                       InputError);
  CHECK_THROWS_AS(ka::find_exobase(r, n, T, -1.0, 1e-3), InputError);
}
