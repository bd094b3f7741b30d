// The bodies catalogue: INI parsing with unit suffixes, one error per kind of bad entry, and the committed
// catalogue's scaling checked against the numbers the paper states for its applications.
#include "kinescape/bodies/catalogue.hpp"
#include "kinescape/constants.hpp"
#include "kinescape/error.hpp"
#include "kinescape/species.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <sstream>
#include <string>

using namespace kinescape;
using namespace kinescape::bodies;

namespace {

constexpr const char* complete_case =
    "# a comment\n"
    "[pluto-like]\n"
    "mass = 1.303e22kg\n"
    "source_mass = a\n"
    "radius = 1188.3km\n"
    "source_radius = b\n"
    "r0 = 3600 km\n"
    "source_r0 = c\n"
    "t0 = 83K\n"
    "source_t0 = assumption: d\n"
    "n0 = 3.8e7cm^-3\n"
    "source_n0 = e\n"
    "species = N2-paper\n"
    "source_species = f\n"
    "note = g\n";

std::vector<BodyCase> parse(const std::string& text) {
  std::istringstream in(text);
  return parse_catalogue(in, "test.ini");
}

/// The complete case with the line starting with key replaced (or removed when replacement is empty).
std::string with_line(const std::string& key, const std::string& replacement) {
  std::istringstream in(complete_case);
  std::string out;
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key + " =", 0) == 0) {
      if (!replacement.empty()) out += replacement + "\n";
    } else {
      out += line + "\n";
    }
  return out;
}

const std::vector<BodyCase>& committed() {
  static const auto catalogue = read_catalogue(KINESCAPE_SOURCE_DIR "/data/bodies/catalogue.ini");
  return catalogue;
}

ScaledCase scaled(const std::string& name) { return scale(find_body(committed(), name).physical()); }

}  // namespace

TEST_CASE("a case is read with its unit suffixes converted to SI and its sources kept") {
  const auto cases = parse(complete_case);
  REQUIRE(cases.size() == 1);
  const BodyCase& b = cases.front();
  CHECK(b.name == "pluto-like");
  CHECK(b.gm == doctest::Approx(constants::gravitational * 1.303e22).epsilon(1e-15).scale(0));
  CHECK(b.radius == doctest::Approx(1.1883e6).epsilon(1e-15).scale(0));
  CHECK(b.r0 == doctest::Approx(3.6e6).epsilon(1e-15).scale(0));
  CHECK(b.t0 == 83.0);
  CHECK(b.n0 == doctest::Approx(3.8e13).epsilon(1e-15).scale(0));
  CHECK(b.species == "N2-paper");
  CHECK(b.sources.at("gm") == "a");  // the mass's source is filed under gm
  CHECK(b.sources.at("n0") == "e");
  CHECK(b.note == "g");
  CHECK(is_assumption(b.sources.at("t0")));
  CHECK_FALSE(is_assumption(b.sources.at("r0")));
}

TEST_CASE("gm is taken in SI and physical() uses the species' VHS cross section at T0") {
  // source_mass still names the number's source.
  const BodyCase b = parse(with_line("mass", "gm = 3.986004418e14")).front();
  CHECK(b.gm == 3.986004418e14);
  BodyCase o = b;
  std::string oxygen("O");
  o.species.swap(oxygen);  // (assigning a literal trips a GCC 12 -Wrestrict false positive here)
  o.t0 = 11358;
  const PhysicalCase p = o.physical();
  // Second route: Bird's VHS law written out, sigma = pi d^2 (T_ref/T)^(omega - 1/2) with d = 3.0e-10 m,
  // omega = 0.8, T_ref = 273 K (species.cpp's O).
  const double d = 3.0e-10;
  CHECK(p.sigma == doctest::Approx(constants::pi * d * d * std::pow(273.0 / 11358.0, 0.3)).epsilon(1e-12).scale(0));
  CHECK(p.m == doctest::Approx(15.999 * constants::atomic_mass_unit).epsilon(1e-12).scale(0));
}

TEST_CASE("every kind of bad entry is one InputError naming the case, the key and what is accepted") {
  const auto message = [](const std::string& text) {
    try {
      parse(text);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK(message(with_line("t0", "")).find("test.ini [pluto-like]: missing t0") != std::string::npos);
  CHECK(message(with_line("source_n0", "")).find("missing source_n0") != std::string::npos);
  CHECK(message(with_line("source_mass", "")).find("missing source_mass") != std::string::npos);
  CHECK(message(with_line("mass", "")).find("missing gm") != std::string::npos);
  CHECK(message(std::string(complete_case) + "gm = 1e12\n").find("give gm or mass, not both") != std::string::npos);
  CHECK(message(with_line("r0", "r0 = 1000miles")).find("test.ini:7: cannot read '1000miles' as a length") !=
        std::string::npos);
  CHECK(message(with_line("t0", "t0 = -5K")).find("t0 = -5 is out of range (accepted: t0 > 0, finite)") !=
        std::string::npos);
  CHECK(message(with_line("r0", "r0 = 1000km")).find("m is below the body's radius") !=
        std::string::npos);
  CHECK(message(with_line("species", "species = Xe")).find("unknown species 'Xe'") != std::string::npos);
  CHECK(message(with_line("note", "colour = blue")).find("unknown key 'colour' in [pluto-like]") != std::string::npos);
  CHECK(message(with_line("note", "source_colour = x")).find("unknown key 'source_colour'") != std::string::npos);
  CHECK(message(with_line("note", "t0 = 90K")).find("key 't0' given twice") != std::string::npos);
  CHECK(message(std::string(complete_case) + complete_case).find("case [pluto-like] defined twice") !=
        std::string::npos);
  CHECK(message(std::string("t0 = 83K\n") + complete_case).find("before the first [name] section") !=
        std::string::npos);
  CHECK(message(with_line("note", "note 83")).find("invalid line 'note 83'") != std::string::npos);
  CHECK(message("# nothing\n").find("no [name] sections") != std::string::npos);
  CHECK_THROWS_AS(read_catalogue("/nonexistent/catalogue.ini"), InputError);
}

TEST_CASE("an unknown body name lists the catalogue's names") {
  const auto cases = parse(complete_case);
  try {
    find_body(cases, "vulcan");
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()) == "unknown body 'vulcan' (accepted: pluto-like)");
  }
}

TEST_CASE("a body's name finds its one case, and a body with several cases asks for one") {
  const auto renamed = [](const std::string& name) {
    std::string t = complete_case;
    return t.replace(t.find("[pluto-like]"), 12, "[" + name + "]");
  };
  const auto cases = parse(renamed("pluto-q0") + renamed("pluto-hot") + renamed("titan-n2"));
  CHECK(find_body(cases, "titan").name == "titan-n2");
  CHECK(find_body(cases, "pluto-hot").name == "pluto-hot");
  try {
    find_body(cases, "pluto");
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()) == "body 'pluto' has 2 cases (pluto-q0, pluto-hot): give one");
  }
  CHECK_THROWS_AS(find_body(cases, "titan-n"), InputError);  // not a body's whole name
  CHECK_THROWS_AS(find_body(cases, ""), InputError);
}

TEST_CASE("the committed catalogue: every case complete, sourced and physical") {
  const auto& cases = committed();
  CHECK(body_names(cases) == "pluto-q0, pluto-solar-medium, early-earth-o, titan-n2, comet-like");
  for (const auto& b : cases) {
    CAPTURE(b.name);
    CHECK_NOTHROW(validate(b));
    for (const char* field : body_fields) CHECK_FALSE(b.sources.at(field).empty());
  }
}

// The paper (sect. 3, application paragraph; published.md A.1-A.4) states lambda0 and Kn0 with "~": read
// as the figures it quotes, i.e. within half a unit of the last quoted digit unless said otherwise.
TEST_CASE("Pluto at solar-medium heating scales to lambda0 ~ 10 and Kn0 ~ 0.01 as the paper says (A.2)") {
  const ScaledCase s = scaled("pluto-solar-medium");
  // "~10": 9.5 <= lambda0 < 10.5 (one significant figure of a two-digit number).
  CHECK(s.lambda0 >= 9.5);
  CHECK(s.lambda0 < 10.5);
  // "~0.01": one significant figure, 0.005 <= Kn0 < 0.015 (we get 0.0073: the paper rounds it up).
  CHECK(s.kn0 >= 0.005);
  CHECK(s.kn0 < 0.015);
  // Independent route for lambda0: v_esc(R0)^2 / C0^2 = (2GM/R0) / (2kT0/m), from the raw numbers.
  const double gm = constants::gravitational * 1.303e22, r0 = 3.6e6, t0 = 83, m = 4.65e-26;
  CHECK(s.lambda0 == doctest::Approx((2 * gm / r0) / (2 * constants::boltzmann * t0 / m)).epsilon(1e-12).scale(0));
}

TEST_CASE("Pluto with all heating below 1450 km has lambda0 ~ 23 (A.1)") {
  const ScaledCase s = scaled("pluto-q0");
  CHECK(s.lambda0 >= 22.5);
  CHECK(s.lambda0 < 23.5);
}

TEST_CASE("early Earth O: exobase lambda ~ 5.3 and Kn0 ~ 0.2 (A.3), with R0 at the exobase (l0 = H0)") {
  const ScaledCase s = scaled("early-earth-o");
  CHECK(s.lambda0 >= 5.25);
  CHECK(s.lambda0 < 5.35);
  CHECK(s.kn0 >= 0.15);
  CHECK(s.kn0 < 0.25);
  // The reconstruction's premise, checked by a second formula: at the exobase l0 = H0 = R0/lambda0.
  CHECK(s.l0 == doctest::Approx(s.h0).epsilon(0.01).scale(0));
}

TEST_CASE("Titan N2 at its exobase: lambda0 of the paper's order ~40 (A.4), l0 = H0") {
  const ScaledCase s = scaled("titan-n2");
  // The paper's "~40" is an order of magnitude: accept 30..50 (we get 47.9 at 155 K, 1500 km).
  CHECK(s.lambda0 > 30);
  CHECK(s.lambda0 < 50);
  CHECK(s.l0 == doctest::Approx(s.h0).epsilon(0.01).scale(0));
}

TEST_CASE("the comet-like case has lambda0 ~ 0.01 (A.4) and a Kn0 inside the table range [1e-3, 1]") {
  const ScaledCase s = scaled("comet-like");
  CHECK(s.lambda0 >= 0.005);
  CHECK(s.lambda0 < 0.015);
  CHECK(s.kn0 >= 1e-3);
  CHECK(s.kn0 <= 1);
}
