#pragma once
// Bodies whose thermal escape the toolkit evaluates: the body (G M, radius), the source surface R0 with
// its n0 and T0, the gas, and where every number comes from. Read from an INI file (data/bodies/catalogue.ini)
// or given on the command line. SI throughout.
#include "kinescape/units.hpp"

#include <iosfwd>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace kinescape::bodies {

/// One case: a body and the lower boundary of its kinetic region.
struct BodyCase {
  std::string name;
  double gm = 0;      ///< G M of the body [m^3 s^-2]
  double radius = 0;  ///< radius of the body [m]
  double r0 = 0;      ///< source radius R0 [m] (>= radius)
  double t0 = 0;      ///< temperature at R0 [K]
  double n0 = 0;      ///< number density at R0 [m^-3]
  std::string species;  ///< a name from species.hpp
  /// Where each number comes from, keyed gm, radius, r0, t0, n0, species (the mass's source is filed under gm).
  std::map<std::string, std::string> sources;
  std::string note;  ///< assumptions and how derived numbers were obtained

  /// The scaling input: molecular mass of the species and its hard-sphere-equivalent (VHS) cross section at T0.
  PhysicalCase physical() const;
};

/// The keys every case needs, in the order they are reported.
inline constexpr const char* body_fields[] = {"gm", "radius", "r0", "t0", "n0", "species"};

/// Throws InputError unless every number is positive and finite, r0 >= radius and the species is known.
void validate(const BodyCase& body);

/// True when a source text marks its number as an assumption (it starts with "assumption").
bool is_assumption(std::string_view source);

/// Parses catalogue INI text: one [name] section per case with gm or mass, radius, r0, t0, n0 (unit
/// suffixes accepted: 1.303e22kg, 3600km, 3.8e7cm-3, 83K; gm is SI), species, source_<key> for each of
/// them, and an optional note. '#' and ';' start comment lines. source names the text in messages.
std::vector<BodyCase> parse_catalogue(std::istream& in, const std::string& source);

/// Reads and parses the catalogue file at path (InputError when it cannot be read).
std::vector<BodyCase> read_catalogue(const std::string& path);

/// The case called name, or the one case of the body called name (names "<body>-<case>": "titan" finds
/// "titan-n2"); unknown name, or a body with several cases -> InputError listing the names.
const BodyCase& find_body(const std::vector<BodyCase>& catalogue, std::string_view name);

/// The case names, comma-separated.
std::string body_names(const std::vector<BodyCase>& catalogue);

}  // namespace kinescape::bodies
