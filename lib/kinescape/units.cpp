#include "kinescape/units.hpp"

#include "kinescape/constants.hpp"
#include "kinescape/error.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <span>
#include <stdexcept>
#include <string>

namespace kinescape {

using constants::boltzmann;
using constants::gravitational;
using constants::pi;

ScaledCase scale(const PhysicalCase& p) {
  require_positive("GM", p.gm);
  require_positive("R0", p.r0);
  require_positive("T0", p.t0);
  require_positive("n0", p.n0);
  require_positive("m", p.m);
  require_positive("sigma", p.sigma);
  ScaledCase s{};
  s.lambda0 = p.gm * p.m / (boltzmann * p.t0 * p.r0);
  s.l0 = 1.0 / (std::sqrt(2.0) * p.n0 * p.sigma);
  s.kn0 = s.l0 / p.r0;
  s.kn_r0 = s.lambda0 * s.kn0;
  s.h0 = p.r0 / s.lambda0;
  s.c0 = std::sqrt(2.0 * boltzmann * p.t0 / p.m);
  s.v_esc0 = std::sqrt(2.0 * p.gm / p.r0);
  s.phi00 = 4.0 * pi * p.r0 * p.r0 * p.n0 * std::sqrt(boltzmann * p.t0 / (2.0 * pi * p.m));
  s.q0 = p.n0 * boltzmann * p.t0 * s.c0;
  s.t_ref = p.r0 / s.c0;
  return s;
}

BodyForScaled physical_for(double lambda0, double kn0, double m, double sigma, double t0, double r0) {
  require_at_least("lambda0", lambda0, 0.0);
  require_positive("Kn0", kn0);
  require_positive("m", m);
  require_positive("sigma", sigma);
  require_positive("T0", t0);
  require_positive("R0", r0);
  BodyForScaled b{};
  b.gm = lambda0 * boltzmann * t0 * r0 / m;
  b.mass = b.gm / gravitational;
  b.n0 = 1.0 / (std::sqrt(2.0) * sigma * kn0 * r0);
  return b;
}

namespace {

struct Suffix {
  std::string_view text;
  double factor;  // SI value of one unit
};

// Mean Earth radius (IUGG) and Earth mass from the IAU 2015 nominal G M_earth.
constexpr double earth_radius = 6.3710e6;  // m
constexpr double earth_mass = 5.9722e24;   // kg

constexpr Suffix length_suffixes[] = {{"m", 1.0}, {"km", 1e3}, {"cm", 1e-2}, {"R_earth", earth_radius}};
constexpr Suffix density_suffixes[] = {{"m-3", 1.0}, {"cm-3", 1e6}};
constexpr Suffix mass_suffixes[] = {
    {"kg", 1.0}, {"g", 1e-3}, {"amu", constants::atomic_mass_unit}, {"M_earth", earth_mass}};
constexpr Suffix temperature_suffixes[] = {{"K", 1.0}};
constexpr Suffix cross_section_suffixes[] = {{"m2", 1.0}, {"cm2", 1e-4}};
constexpr Suffix speed_suffixes[] = {{"m/s", 1.0}, {"km/s", 1e3}};

struct Dimension {
  std::string_view name;
  std::span<const Suffix> suffixes;
};

constexpr Dimension dimensions[] = {
    {"length", length_suffixes},
    {"density", density_suffixes},
    {"mass", mass_suffixes},
    {"temperature", temperature_suffixes},
    {"cross section", cross_section_suffixes},
    {"speed", speed_suffixes},
};

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

[[noreturn]] void reject_quantity(std::string_view text, const Dimension& dim) {
  std::string accepted;
  for (const auto& s : dim.suffixes) accepted += (accepted.empty() ? "" : ", ") + std::string(s.text);
  throw InputError("cannot read '" + std::string(text) + "' as a " + std::string(dim.name) +
                   " (accepted: a number, optionally followed by one of " + accepted + ")");
}

}  // namespace

double parse_quantity(std::string_view text, std::string_view dimension) {
  const auto dim = std::ranges::find(dimensions, dimension, &Dimension::name);
  if (dim == std::end(dimensions))
    throw std::logic_error("parse_quantity: unknown dimension " + std::string(dimension));

  std::string_view body = trim(text);
  if (body.starts_with('+')) body.remove_prefix(1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(body.data(), body.data() + body.size(), value);
  if (ec != std::errc{} || end == body.data()) reject_quantity(text, *dim);

  // "cm^-3" and "cm-3" are the same unit.
  std::string unit(trim(body.substr(static_cast<std::size_t>(end - body.data()))));
  std::erase(unit, '^');
  if (unit.empty()) return value;
  const auto suffix = std::ranges::find(dim->suffixes, unit, &Suffix::text);
  if (suffix == dim->suffixes.end()) reject_quantity(text, *dim);
  return value * suffix->factor;
}

}  // namespace kinescape
