#include "kinescape/analytic/collisionless.hpp"

#include <array>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "kinescape/analytic/jeans.hpp"
#include "kinescape/error.hpp"

// Velocity space at radius r: radial component v_r, tangential 2-D vector v_t (w = |v_t|). A molecule
// reaches back to the source iff its radial kinetic term at R0 is positive:
//   v_r0^2 = v^2 + lambda0 (1 - 1/r) - r^2 w^2 > 0.
// Along the orbit v_r^2 = E + lambda0 x - L^2 x^2 with x = 1/r', which is concave in x, so positivity at
// x = 1 (the source) and x = 1/r (here) means no turning point between them. Bound molecules (v^2 <
// lambda0/r) appear with both signs of v_r and the same f, unbound ones only with v_r > 0. Splitting
// the two keeps the net flux free of the up/down cancellation that would otherwise cost e^lambda0 digits.

namespace kinescape::analytic {

namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();

/// Velocity moments M_ij = Int f v_r^i w^(2j) d^3v that the state needs.
struct Moments {
  double m00 = 0, m10 = 0, m20 = 0, m30 = 0, m01 = 0, m11 = 0;
};

struct MomentIndex {
  int i;  // power of v_r
  int j;  // power of w^2
  double Moments::*slot;
};
constexpr std::array<MomentIndex, 6> moment_indices{{{0, 0, &Moments::m00},
                                                     {1, 0, &Moments::m10},
                                                     {2, 0, &Moments::m20},
                                                     {3, 0, &Moments::m30},
                                                     {0, 1, &Moments::m01},
                                                     {1, 1, &Moments::m11}}};

/// P(2, d) = 1 - (1 + d) e^-d, by its series where the closed form would cancel.
double lower_gamma2(double d) {
  if (d >= 1.0) return 1.0 - (1.0 + d) * std::exp(-d);
  double term = d;  // d^k / k!, starting at k = 1
  double sum = 0.0;
  for (int k = 2; term > 1e-17 * sum; ++k) {
    term *= d / k;
    sum += term;
  }
  return std::exp(-d) * sum;  // e^-d (e^d - 1 - d)
}

/// Int_{x1}^{x1+d} s^j e^-s ds for j = 0, 1: the tangential integral (1/pi) Int e^-w^2 w^(2j) d^2v_t over
/// the ring x1 < w^2 < x1 + d, in a form free of cancellation; d may be infinite.
double tangential_ring(int j, double x1, double d) {
  const double opened = std::isinf(d) ? 1.0 : -std::expm1(-d);
  if (j == 0) return std::exp(-x1) * opened;
  return std::exp(-x1) * (x1 * opened + (std::isinf(d) ? 1.0 : lower_gamma2(d)));
}

/// Adaptive 31-point Gauss–Kronrod to an absolute tolerance. Boost 1.74's own recursion compares the
/// error of the panel mapped onto [-1, 1] with the tolerance of the unmapped one, so on panels narrower
/// than ~1e-2 it bisects down to its depth limit; this recursion scales the panel error back.
template <class F>
double adaptive_gauss_kronrod(const F& f, double lo, double hi, double abs_tolerance, int depth) {
  double mapped_error = 0.0;
  const double estimate =
      boost::math::quadrature::gauss_kronrod<double, 31>::integrate(f, lo, hi, 0, 0.0, &mapped_error);
  if (depth == 0 || 0.5 * (hi - lo) * mapped_error <= abs_tolerance) return estimate;
  const double mid = 0.5 * (lo + hi);
  return adaptive_gauss_kronrod(f, lo, mid, 0.5 * abs_tolerance, depth - 1) +
         adaptive_gauss_kronrod(f, mid, hi, 0.5 * abs_tolerance, depth - 1);
}

/// Int_0^width f(s) ds to ~1e-13 relative for an integrand that changes over `layer` next to s = 0, where
/// the tangential disc opens up: geometric breakpoints layer 4^k give every panel one scale. An infinite
/// width stops at s = 9: there the integrand carries e^-v^2 with v >= s, below 1e-35 of its start.
template <class F>
double integrate_with_layer(const F& f, double width, double layer) {
  constexpr double relative_tolerance = 1e-13;
  constexpr int max_depth = 12;
  constexpr double gaussian_reach = 9.0;
  const double end = std::isinf(width) ? gaussian_reach : width;
  std::vector<double> breaks{0.0};
  for (double step = layer; layer > 0.0 && step < end; step *= 4.0) breaks.push_back(step);
  breaks.push_back(end);
  double magnitude = 0.0;
  for (std::size_t k = 0; k + 1 < breaks.size(); ++k)
    magnitude +=
        std::abs(boost::math::quadrature::gauss_kronrod<double, 31>::integrate(f, breaks[k], breaks[k + 1], 0));
  const double abs_tolerance = relative_tolerance * magnitude / static_cast<double>(breaks.size() - 1);
  double sum = 0.0;
  for (std::size_t k = 0; k + 1 < breaks.size(); ++k)
    sum += adaptive_gauss_kronrod(f, breaks[k], breaks[k + 1], abs_tolerance, max_depth);
  return sum;
}

/// Adds pi^(-1/2) Int v^i e^-v^2 ring_j(x1, d) over one piece of the accessible space to every moment.
/// The piece is parametrised by an offset s in [0, width]: |v_r| = speed(s), tangential ring x1(s) < w^2 <
/// x1(s) + d(s), each written so that the small differences near the piece's edges come out exact. A
/// bound piece stands for both signs of v_r: it doubles the even moments and cancels the odd ones.
template <class Speed, class Inner, class Width>
void add_piece(Moments& m, bool bound, double width, double layer, Speed speed, Inner x1, Width d) {
  if (!(width > 0.0)) return;
  for (const auto& [i, j, slot] : moment_indices) {
    if (bound && i % 2 == 1) continue;
    const auto integrand = [&, i = i, j = j](double s) {
      const double v = speed(s);
      return std::pow(v, i) * std::exp(-v * v) * tangential_ring(j, x1(s), d(s));
    };
    m.*slot += (bound ? 2.0 : 1.0) * integrate_with_layer(integrand, width, layer) / std::sqrt(std::numbers::pi);
  }
}

/// Moments over the accessible velocity space at r, without the Liouville factor e^-(lambda0 (1 - 1/r)).
Moments accessible_moments(double lambda0, double r) {
  const double r2 = r * r;
  const double c = r2 - 1.0;                    // coefficient of w^2 in the angular-momentum term
  const double a = lambda0 * (1.0 - 1.0 / r);   // potential climbed from the source
  const double b = lambda0 / r;                 // v_esc(r)^2
  const double v_b = std::sqrt(b);
  const double v_c = std::sqrt(lambda0 * (r - 1.0)) / r;  // bound: below it angular momentum binds first
  const double gap = (lambda0 / r2) / (v_b + v_c);          // v_b - v_c without cancellation
  // Largest w^2 that still reaches the source.
  const auto disc = [&](double v) { return c == 0.0 ? infinity : (v * v + a) / c; };
  const auto none = [](double) { return 0.0; };

  Moments m;
  // Bound, |v_r| < v_c: the disc edge limits w.
  add_piece(m, true, v_c, 0.0, [](double s) { return s; }, none, [&](double s) { return disc(s); });
  // Bound, v_c < |v_r| < v_b (s = v_b - |v_r|): boundedness limits w^2 < b - v_r^2.
  add_piece(m, true, gap, 0.0, [&](double s) { return v_b - s; }, none,
            [&](double s) { return s * (2.0 * v_b - s); });
  // Unbound, v_c < v_r < v_b (s = v_r - v_c): w^2 from b - v_r^2 up to the disc edge, a ring that opens
  // over the width where r^2 (v_r^2 - v_c^2)/c reaches 1.
  const double middle_layer = c > 0.0 ? (c / r2) / (std::sqrt(v_c * v_c + c / r2) + v_c) : 0.0;
  add_piece(
      m, false, gap, middle_layer, [&](double s) { return v_c + s; },
      [&](double s) { return (gap - s) * (v_b + v_c + s); },
      [&](double s) { return c == 0.0 ? infinity : r2 * s * (s + 2.0 * v_c) / c; });
  // Unbound, v_r > v_b (s = v_r - v_b): the disc edge limits w; it moves by 1 over sqrt(b + c) - v_b.
  const double tail_layer = c > 0.0 ? c / (std::sqrt(b + c) + v_b) : 0.0;
  add_piece(m, false, infinity, tail_layer, [&](double s) { return v_b + s; }, none,
            [&](double s) { return disc(v_b + s); });
  return m;
}

}  // namespace

double collisionless_escape_fraction(double lambda0) {
  require_at_least("lambda0", lambda0, 0.0);
  return jeans_escape_factor(lambda0);
}

CollisionlessState collisionless_state(double lambda0, double r) {
  // e^-lambda0 underflows near 700; 500 leaves room for the density's r^-2 fall-off far out.
  require_between("lambda0", lambda0, 0.0, 500.0);
  require_at_least("r", r, 1.0);

  Moments m = accessible_moments(lambda0, r);
  const double liouville = std::exp(-lambda0 * (1.0 - 1.0 / r));
  for (const auto& index : moment_indices) m.*index.slot *= liouville;

  const double area = 2.0 * std::sqrt(std::numbers::pi) * r * r;  // 4 pi r^2 in Phi00 per (n0 C0)
  CollisionlessState s{};
  s.r = r;
  s.n = m.m00;
  s.u = m.m10 / m.m00;
  s.flux = area * m.m10;
  s.T_par = 2.0 * (m.m20 / m.m00 - s.u * s.u);
  s.T_perp = m.m01 / m.m00;
  s.T = (s.T_par + 2.0 * s.T_perp) / 3.0;
  // n <c_r c^2> with c = v - u e_r, expanded in raw moments (u M00 = M10).
  s.q = m.m30 - 3.0 * s.u * m.m20 + 2.0 * s.u * s.u * m.m10 + m.m11 - s.u * m.m01;
  s.energy_flux = area * (m.m30 + m.m11 - lambda0 / r * m.m10);
  return s;
}

std::vector<CollisionlessState> collisionless_profile(double lambda0, std::span<const double> r) {
  std::vector<CollisionlessState> profile;
  profile.reserve(r.size());
  for (const double radius : r) profile.push_back(collisionless_state(lambda0, radius));
  return profile;
}

}  // namespace kinescape::analytic
