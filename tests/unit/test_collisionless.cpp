#include "kinescape/analytic/collisionless.hpp"

#include <doctest/doctest.h>

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/quadrature/tanh_sinh.hpp>
#include <boost/math/special_functions/gamma.hpp>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <boost/random/uniform_01.hpp>
#include <cmath>
#include <numbers>
#include <vector>

#include "kinescape/error.hpp"

namespace ka = kinescape::analytic;
using doctest::Approx;
using kinescape::InputError;

namespace {

constexpr double pi = std::numbers::pi;
const double sqrt_pi = std::sqrt(pi);

/// The state's derived quantities from raw velocity moments M_ij = Int f v_r^i |v_t|^(2j) d^3v, with the
/// heat flux written out as the binomial expansion of n <c_r (c_r^2 + w^2)>, c_r = v_r - u.
struct RawMoments {
  double m00, m10, m20, m30, m01, m11;
};
ka::CollisionlessState from_raw(const RawMoments& m, double r, double lambda0) {
  ka::CollisionlessState s{};
  s.r = r;
  s.n = m.m00;
  s.u = m.m10 / m.m00;
  s.flux = 2.0 * sqrt_pi * r * r * m.m10;
  s.T_par = 2.0 * (m.m20 / m.m00 - s.u * s.u);
  s.T_perp = m.m01 / m.m00;
  s.T = (s.T_par + 2.0 * s.T_perp) / 3.0;
  const double u = s.u;
  s.q = m.m30 - 3.0 * u * m.m20 + 3.0 * u * u * m.m10 - u * u * u * m.m00 + m.m11 - u * m.m01;
  s.energy_flux = 2.0 * sqrt_pi * r * r * (m.m30 + m.m11 - lambda0 / r * m.m10);
  return s;
}

void check_state(const ka::CollisionlessState& got, const ka::CollisionlessState& want, double rtol) {
  CHECK(got.r == want.r);
  CHECK(got.n == Approx(want.n).epsilon(rtol).scale(0));
  CHECK(got.u == Approx(want.u).epsilon(rtol).scale(0));
  CHECK(got.flux == Approx(want.flux).epsilon(rtol).scale(0));
  CHECK(got.T_par == Approx(want.T_par).epsilon(rtol).scale(0));
  CHECK(got.T_perp == Approx(want.T_perp).epsilon(rtol).scale(0));
  CHECK(got.T == Approx(want.T).epsilon(rtol).scale(0));
  CHECK(got.q == Approx(want.q).epsilon(rtol).scale(0));
  CHECK(got.energy_flux == Approx(want.energy_flux).epsilon(rtol).scale(0));
}

/// lambda0 = 0: the gas at r is the source Maxwellian restricted to the cone of directions within
/// theta_c of e_r, sin theta_c = 1/r (straight lines from the unit sphere), so every moment is a speed
/// integral times a polynomial in c = cos theta_c (written so that large r does not cancel).
ka::CollisionlessState cone_state(double r) {
  const double s2 = 1.0 / (r * r);  // sin^2 theta_c
  const double c = std::sqrt(1.0 - s2);
  const double one_minus_c = s2 / (1.0 + c);
  const RawMoments m{one_minus_c / 2.0,
                     s2 / (2.0 * sqrt_pi),
                     one_minus_c * (1.0 + c + c * c) / 4.0,
                     s2 * (1.0 + c * c) / (2.0 * sqrt_pi),
                     one_minus_c * one_minus_c * (2.0 + c) / 4.0,
                     s2 * s2 / (2.0 * sqrt_pi)};
  return from_raw(m, r, 0.0);
}

/// r = 1: upward, the half Maxwellian; downward, the bound molecules (v^2 < lambda0) in every direction.
/// Both are isotropic within their hemispheres, so <v_r^2> = <v^2>/3, <w^2> = 2<v^2>/3, and the speed
/// integrals are incomplete gamma functions: Int_0^sqrt(l) v^k e^-v^2 dv = Gamma((k+1)/2) P((k+1)/2, l)/2.
ka::CollisionlessState source_state(double lambda0) {
  using boost::math::gamma_p;
  const double l = lambda0;
  const double n = 0.5 * (1.0 + gamma_p(1.5, l));
  const double n_v2 = 0.75 * (1.0 + gamma_p(2.5, l));
  // Only upward escaping molecules carry odd moments: 2 pi Int_0^1 mu dmu = pi times
  // Int_sqrt(l)^inf v^3 e^-v^2 = (1 + l) e^-l / 2 and Int v^5 e^-v^2 = (l^2 + 2l + 2) e^-l / 2.
  const double m10 = (1.0 + l) * std::exp(-l) / (2.0 * sqrt_pi);
  const double m_odd_v2 = (l * l + 2.0 * l + 2.0) * std::exp(-l) / (2.0 * sqrt_pi);
  const RawMoments m{n, m10, n_v2 / 3.0, m_odd_v2 / 3.0, 2.0 * n_v2 / 3.0, 2.0 * m_odd_v2 / 3.0};
  return from_raw(m, 1.0, lambda0);
}

/// The state by a 2-D quadrature in spherical velocity coordinates (speed v, mu = cos of the angle to e_r),
/// testing accessibility as stated: reaching back to R0 means v_r0^2 = v^2 mu^2 + a - (r^2-1) v^2 (1-mu^2) > 0,
/// and moving down also needs v^2 < lambda0/r. Central moments are integrated directly.
ka::CollisionlessState spherical_state(double lambda0, double r) {
  static boost::math::quadrature::tanh_sinh<double> tanh_sinh;
  const double a = lambda0 * (1.0 - 1.0 / r);
  const double b = lambda0 / r;
  const auto mu_min = [&](double v) { return std::sqrt(std::max(0.0, 1.0 - (v * v + a) / (r * r * v * v))); };
  // Pieces: below v_all every upward direction reaches R0; above sqrt(b) nothing moves down.
  const double v_all = std::sqrt(a / (r * r - 1.0));
  const auto moment = [&](auto weight) {  // weight(v_r, w^2)
    const auto over_mu = [&](double v) {
      const auto at = [&](double mu) { return weight(v * mu, v * v * (1.0 - mu * mu)); };
      using boost::math::quadrature::gauss_kronrod;
      double sum = gauss_kronrod<double, 15>::integrate(at, mu_min(v), 1.0, 0);
      if (v * v < b) sum += gauss_kronrod<double, 15>::integrate(at, -1.0, -mu_min(v), 0);
      return 2.0 * pi * v * v * std::exp(-v * v) * sum;
    };
    std::vector<double> breaks{0.0};
    if (v_all > 0.0) breaks.push_back(v_all);
    if (b > 0.0) breaks.push_back(std::sqrt(b));
    breaks.push_back(breaks.back() + 12.0);
    double total = 0.0;
    for (std::size_t k = 0; k + 1 < breaks.size(); ++k)
      total += tanh_sinh.integrate(over_mu, breaks[k], breaks[k + 1], 1e-13);
    return std::exp(-a) * total / (pi * sqrt_pi);
  };
  ka::CollisionlessState s{};
  s.r = r;
  s.n = moment([](double, double) { return 1.0; });
  s.flux = 2.0 * sqrt_pi * r * r * moment([](double v_r, double) { return v_r; });
  s.u = s.flux / (2.0 * sqrt_pi * r * r * s.n);
  const double u = s.u;
  s.T_par = 2.0 * moment([u](double v_r, double) { return (v_r - u) * (v_r - u); }) / s.n;
  s.T_perp = moment([](double, double w2) { return w2; }) / s.n;
  s.T = (s.T_par + 2.0 * s.T_perp) / 3.0;
  s.q = moment([u](double v_r, double w2) { return (v_r - u) * ((v_r - u) * (v_r - u) + w2); });
  s.energy_flux =
      2.0 * sqrt_pi * r * r * moment([b](double v_r, double w2) { return v_r * (v_r * v_r + w2 - b); });
  return s;
}

/// Whether a molecule at r with (v_r, w) came from the source, by tracing its orbit back explicitly:
/// one moving down must be bound (nothing comes in from infinity), and going back in time it must pass
/// R0 before its periapsis, the larger root x of L^2 x^2 - lambda0 x - E (x = 1/r').
bool traced_back_to_source(double lambda0, double r, double v_r, double w) {
  const double energy = v_r * v_r + w * w - lambda0 / r;
  if (v_r < 0.0 && energy >= 0.0) return false;
  const double L2 = r * r * w * w;
  if (L2 == 0.0) return true;
  const double x_periapsis = (lambda0 + std::sqrt(lambda0 * lambda0 + 4.0 * L2 * energy)) / (2.0 * L2);
  return x_periapsis > 1.0;
}

}  // namespace

TEST_CASE("lambda0 = 0: the profile is the source Maxwellian seen through the cone sin(theta) < 1/r") {
  for (const double r : {1.0, 1.0001, 1.05, 1.5, 4.0, 30.0, 1000.0}) {
    CAPTURE(r);
    check_state(ka::collisionless_state(0.0, r), cone_state(r), 1e-11);
    // The density is the solid-angle fraction of the source seen from r.
    CHECK(ka::collisionless_state(0.0, r).n ==
          Approx((1.0 - std::sqrt(1.0 - 1.0 / (r * r))) / 2.0).epsilon(r > 10 ? 1e-7 : 1e-10).scale(0));
  }
  // At the source: a half Maxwellian, T_perp = 1, T_par = 2 (<v_r^2> - <v_r>^2) = 2 (1/2 - 1/pi).
  const auto source = ka::collisionless_state(0.0, 1.0);
  CHECK(source.n == Approx(0.5).epsilon(1e-14).scale(0));
  CHECK(source.u == Approx(1.0 / sqrt_pi).epsilon(1e-14).scale(0));
  CHECK(source.T_perp == Approx(1.0).epsilon(1e-14).scale(0));
  CHECK(source.T_par == Approx(1.0 - 2.0 / pi).epsilon(1e-13).scale(0));
}

TEST_CASE("at r = 1 the gas is the half Maxwellian plus the returning bound molecules") {
  for (const double lambda0 : {0.0, 0.5, 2.0, 5.0, 10.0, 15.0, 100.0, 400.0}) {
    CAPTURE(lambda0);
    check_state(ka::collisionless_state(lambda0, 1.0), source_state(lambda0), 1e-11);
  }
  // Limits: nothing returns at lambda0 = 0; almost everything does at large lambda0 (a full Maxwellian).
  CHECK(ka::collisionless_state(0.0, 1.0).n == Approx(0.5).epsilon(1e-14).scale(0));
  const auto deep = ka::collisionless_state(40.0, 1.0);
  CHECK(deep.n == Approx(1.0).epsilon(1e-12).scale(0));
  CHECK(deep.T == Approx(1.0).epsilon(1e-12).scale(0));
}

TEST_CASE("number and energy fluxes are the same at every radius and equal the source's escaping flux") {
  std::vector<double> radii{1.0, 1.0000001, 1.001, 1.3, 2.0, 5.0, 12.0, 40.0, 100.0, 1e4};
  for (const double lambda0 : {0.0, 2.0, 5.0, 10.0, 15.0}) {
    CAPTURE(lambda0);
    // Escaping molecules carry (lambda0 + 2)/(lambda0 + 1) kT0 each to infinity (formulas.md).
    const double escaping = (1.0 + lambda0) * std::exp(-lambda0);
    const double energy = escaping * (lambda0 + 2.0) / (lambda0 + 1.0);
    CHECK(ka::collisionless_escape_fraction(lambda0) == Approx(escaping).epsilon(1e-15).scale(0));
    const auto profile = ka::collisionless_profile(lambda0, radii);
    REQUIRE(profile.size() == radii.size());
    for (std::size_t k = 0; k < radii.size(); ++k) {
      CAPTURE(radii[k]);
      CHECK(profile[k].r == radii[k]);
      CHECK(profile[k].flux == Approx(escaping).epsilon(1e-11).scale(0));
      CHECK(profile[k].energy_flux == Approx(energy).epsilon(1e-11).scale(0));
    }
  }
}

TEST_CASE("the profile equals a 2-D quadrature over the accessible velocity space in spherical coordinates") {
  struct Point {
    double lambda0, r;
  };
  // The direct central moment q = n <c_r c^2> sums bound contributions of both signs down to the escaping
  // part, a fraction ~e^-(lambda0/r): keeping that above ~1e-6 leaves the reference good to 1e-9.
  for (const Point p : {Point{2.0, 1.05}, Point{5.0, 1.7}, Point{10.0, 3.0}, Point{15.0, 1.2}, Point{3.0, 25.0},
                        Point{25.0, 2.0}}) {
    CAPTURE(p.lambda0);
    CAPTURE(p.r);
    check_state(ka::collisionless_state(p.lambda0, p.r), spherical_state(p.lambda0, p.r), 1e-9);
  }
}

TEST_CASE("far field: n r^2 and n r^4 T_perp tend to the escaping molecules' limits") {
  // Far out only escaping molecules remain (the bound ones fall off a factor ~r^-1/2 faster), with
  // n = (1/(2 sqrt(pi) r^2)) <1/v_inf> over the emitted flux-weighted distribution 2 v_r e^-(v_r^2 + s)
  // (s = |v_t0|^2) and |v_t| = |v_t0|/r. With sigma = v_r^2 + s, v_inf^2 = sigma - lambda0 this gives
  //   n r^2 -> e^-l (1/2 + l)/2,   n r^4 T_perp -> e^-l (3/4 + l + l^2)/4.
  for (const double lambda0 : {0.0, 2.0, 5.0}) {
    CAPTURE(lambda0);
    const double l = lambda0;
    const double nr2 = std::exp(-l) * (0.5 + l) / 2.0;
    const double nr4_T_perp = std::exp(-l) * (0.75 + l + l * l) / 4.0;
    const double r = 1e8;
    const auto far = ka::collisionless_state(lambda0, r);
    const double rtol = lambda0 == 0.0 ? 1e-12 : 1e-3;
    CHECK(far.n * r * r == Approx(nr2).epsilon(rtol).scale(0));
    CHECK(far.n * far.T_perp * std::pow(r, 4) == Approx(nr4_T_perp).epsilon(rtol).scale(0));
    // T_perp itself goes to zero as r^-2.
    CHECK(far.T_perp < 1e-14);
    if (lambda0 > 0.0) {
      // The remainder is the bound population: it shrinks like r^-1/2.
      const auto nearer = ka::collisionless_state(lambda0, r / 100.0);
      const double shrink = (nearer.n * r * r / 1e4 - nr2) / (far.n * r * r - nr2);
      CHECK(shrink == Approx(10.0).epsilon(0.05).scale(0));
    }
  }
}

TEST_CASE("Monte Carlo: emitted molecules escape at the computed rate and carry the computed energy") {
  boost::random::mt19937 rng(20110415);
  boost::random::uniform_01<double> uniform;
  boost::random::normal_distribution<double> tangential(0.0, std::sqrt(0.5));  // kT0/m = 1/2
  const double lambda0 = 5.0;
  const int emitted = 200000;
  int escaped = 0;
  double energy_sum = 0.0;
  double energy_sq_sum = 0.0;
  for (int k = 0; k < emitted; ++k) {
    // One-way flux of the source Maxwellian: v_r = sqrt(-ln U), tangential components normal.
    const double v_r = std::sqrt(-std::log(1.0 - uniform(rng)));
    const double w1 = tangential(rng);
    const double w2 = tangential(rng);
    const double energy = v_r * v_r + w1 * w1 + w2 * w2 - lambda0;  // kT0, conserved along the orbit
    if (energy < 0.0) continue;  // bound: falls back onto the source
    ++escaped;
    energy_sum += energy;
    energy_sq_sum += energy * energy;
  }
  const double p = ka::collisionless_escape_fraction(lambda0);
  const double sigma = std::sqrt(p * (1.0 - p) / emitted);
  CHECK(std::abs(static_cast<double>(escaped) / emitted - p) < 4.0 * sigma);
  const auto far = ka::collisionless_state(lambda0, 7.0);
  const double mean_energy = energy_sum / escaped;
  const double energy_sigma = std::sqrt((energy_sq_sum / escaped - mean_energy * mean_energy) / escaped);
  CHECK(std::abs(mean_energy - far.energy_flux / far.flux) < 4.0 * energy_sigma);
}

TEST_CASE("Monte Carlo: sampled velocities at r traced back along their orbits give n, u and T_perp") {
  boost::random::mt19937 rng(4242);
  boost::random::normal_distribution<double> component(0.0, std::sqrt(0.5));  // density pi^-3/2 e^-v^2
  struct Point {
    double lambda0, r;
  };
  for (const Point p : {Point{5.0, 2.0}, Point{2.0, 1.3}}) {
    CAPTURE(p.lambda0);
    CAPTURE(p.r);
    const int samples = 200000;
    int reached = 0;
    double v_r_sum = 0.0, v_r_sq_sum = 0.0, w2_sum = 0.0, w2_sq_sum = 0.0;
    for (int k = 0; k < samples; ++k) {
      const double v_r = component(rng);
      const double w1 = component(rng);
      const double w2 = component(rng);
      const double w_sq = w1 * w1 + w2 * w2;
      if (!traced_back_to_source(p.lambda0, p.r, v_r, std::sqrt(w_sq))) continue;
      ++reached;
      v_r_sum += v_r;
      v_r_sq_sum += v_r * v_r;
      w2_sum += w_sq;
      w2_sq_sum += w_sq * w_sq;
    }
    // Liouville: f = e^-(lambda0 (1 - 1/r)) times the sampled density on the accessible part.
    const double liouville = std::exp(-p.lambda0 * (1.0 - 1.0 / p.r));
    const double fraction = static_cast<double>(reached) / samples;
    const auto state = ka::collisionless_state(p.lambda0, p.r);
    const double fraction_sigma = std::sqrt(fraction * (1.0 - fraction) / samples);
    CHECK(std::abs(liouville * fraction - state.n) < 4.0 * liouville * fraction_sigma);
    const double u = v_r_sum / reached;
    CHECK(std::abs(u - state.u) < 4.0 * std::sqrt((v_r_sq_sum / reached - u * u) / reached));
    const double T_perp = w2_sum / reached;
    CHECK(std::abs(T_perp - state.T_perp) < 4.0 * std::sqrt((w2_sq_sum / reached - T_perp * T_perp) / reached));
  }
}

TEST_CASE("collisionless inputs out of range are rejected") {
  CHECK_THROWS_AS(ka::collisionless_escape_fraction(-1.0), InputError);
  CHECK_THROWS_AS(ka::collisionless_state(-0.1, 2.0), InputError);
  CHECK_THROWS_AS(ka::collisionless_state(501.0, 2.0), InputError);
  CHECK_THROWS_WITH_AS(ka::collisionless_state(2.0, 0.5), "r = 0.5 is out of range (accepted: r >= 1, finite)",
                       InputError);
  CHECK_THROWS_AS(ka::collisionless_state(2.0, std::nan("")), InputError);
  const std::vector<double> radii{1.0, 0.9};
  CHECK_THROWS_AS(ka::collisionless_profile(2.0, radii), InputError);
}
