#pragma once
// Physical constants (CODATA 2018, exact where SI defines them).
namespace kinescape::constants {
inline constexpr double pi = 3.141592653589793238462643383279502884;
inline constexpr double boltzmann = 1.380649e-23;           // J/K (exact)
inline constexpr double gravitational = 6.67430e-11;        // m^3 kg^-1 s^-2
inline constexpr double atomic_mass_unit = 1.66053906660e-27;  // kg
}  // namespace kinescape::constants
