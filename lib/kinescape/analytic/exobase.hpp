#pragma once
// Nominal exobase of a sampled profile: the lowest radius where the mean free path l = Kn0/n reaches the
// scale height H = T r^2/lambda0 (large lambda) or the radius itself (small lambda). Units: length R0,
// density n0, temperature T0.
#include <span>
#include <string>

namespace kinescape::analytic {

enum class ExobaseCriterion {
  scale_height,  ///< l = H
  curvature,     ///< l = r
  automatic,     ///< l = min(H, r): H < r exactly where the local lambda = lambda0/(r T) exceeds 1
};

struct Exobase {
  bool found;              ///< false: no exobase inside the domain
  double r;                ///< R0, the crossing interpolated linearly in log(l/L) (if found)
  double n, T;             ///< local n (n0, interpolated in log n) and T (T0, linearly) at r
  double lambda;           ///< local Jeans parameter lambda0/(r T)
  ExobaseCriterion used;   ///< the length that fixed it (under automatic: the smaller of H and r at the
                           ///< crossing); if not found, the criterion asked for
  double max_ratio;        ///< if not found: the largest l/L over the samples
  double max_ratio_r;      ///< if not found: the radius of that sample
  /// e.g. "r_exo = 3.21 R0 (l = H, lambda = 2.9)" or "no exobase inside the domain (max l/H = 0.3 at r = 40)".
  std::string describe() const;
};

/// Lowest radius where the mean free path l = kn0/n reaches the chosen length L (H = T r^2/lambda0, or r;
/// automatic: min(H, r)). If l >= L already at r.front(), the exobase is reported there. Requires at
/// least two samples, r strictly increasing and positive, n and T positive, lambda0 >= 0, kn0 > 0.
Exobase find_exobase(std::span<const double> r, std::span<const double> n, std::span<const double> T,
                     double lambda0, double kn0, ExobaseCriterion criterion = ExobaseCriterion::automatic);

}  // namespace kinescape::analytic
