#pragma once
// Isothermal (T0) atmosphere in hydrostatic equilibrium, dp/dr = -n GMm/r^2 with p = n k T0: the dense
// region at large lambda0. Units: length R0, density n0.

namespace kinescape::analytic {

/// n/n0 = exp(lambda0 (1/r - 1)) at r/R0 (lambda0 >= 0, r > 0).
double barometric_density(double lambda0, double r);

/// Column Int_{r_lo}^{r_hi} n dr' in n0 R0 (lambda0 >= 0, 0 < r_lo <= r_hi finite, lambda0/r_lo <= 700).
/// Divided by Kn0 it is the number of mean free paths l = Kn0/n between the two radii. The isothermal
/// density tends to e^-lambda0 > 0 far out, so the column to infinity diverges.
double barometric_column(double lambda0, double r_lo, double r_hi);

}  // namespace kinescape::analytic
