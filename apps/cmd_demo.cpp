// `kinescape demo`: a short tour (a few seconds) of what the toolkit computes, for a first look: the
// paper's N2 set-up at lambda0 = 10, Kn0 = 1e-3 in SI, the analytic escape estimates, and a small
// collisionless DSMC run checked against its exact escape rate.
#include "cli.hpp"
#include "commands.hpp"
#include "kinescape/analytic/chapman_enskog.hpp"
#include "kinescape/analytic/collisionless.hpp"
#include "kinescape/analytic/isentropic.hpp"
#include "kinescape/analytic/jeans.hpp"
#include "kinescape/dsmc/simulation.hpp"
#include "kinescape/error.hpp"
#include "kinescape/species.hpp"
#include "kinescape/units.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

namespace kinescape::cli {

namespace {

// The paper's reference set-up (Volkov et al. 2011): N2 hard spheres, T0 = 100 K, R0 = 1000 km.
constexpr double paper_lambda0 = 10.0;
constexpr double paper_kn0 = 1e-3;
constexpr double paper_t0 = 100.0;  // K
constexpr double paper_r0 = 1e6;    // m

/// One section of the tour: a report, optionally followed by a small table of values at several radii
/// (JSON: the report's keys plus "profile", an array of one object per row).
struct Section {
  std::string key;
  io::Report report;
  std::vector<std::string> columns = {};
  std::vector<std::vector<double>> rows = {};

  void print(std::ostream& os) const {
    report.print_table(os);
    if (columns.empty()) return;
    char cell[32];
    os << "   ";
    for (const auto& c : columns) {
      std::snprintf(cell, sizeof cell, " %11s", c.c_str());
      os << cell;
    }
    os << '\n';
    for (const auto& row : rows) {
      os << "   ";
      for (double v : row) {
        std::snprintf(cell, sizeof cell, " %11.5g", v);
        os << cell;
      }
      os << '\n';
    }
  }

  nlohmann::ordered_json to_json() const {
    auto j = report.to_json();
    if (columns.empty()) return j;
    auto profile = nlohmann::ordered_json::array();
    for (const auto& row : rows) {
      nlohmann::ordered_json o;
      for (std::size_t i = 0; i < columns.size(); ++i) o[columns[i]] = row[i];
      profile.push_back(o);
    }
    j["profile"] = profile;
    return j;
  }
};

Section scaling_section(const Species& gas, const ScaledCase& s, const BodyForScaled& body) {
  Section sec{"scaling", io::Report("1. The paper's N2 set-up in SI (kinescape scale --lambda0 10 --kn0 1e-3)")};
  auto& r = sec.report;
  r.add("species", std::string(gas.name), "gas");
  r.add("m", gas.mass, "kg", "molecular mass m");
  r.add("sigma", gas.cross_section(), "m^2", "hard-sphere cross section sigma");
  r.add("t0", paper_t0, "K", "source temperature T0");
  r.add("r0", paper_r0, "m", "source radius R0");
  r.add("mass", body.mass, "kg", "body mass M giving lambda0 = 10");
  r.add("n0", body.n0, "m^-3", "source density n0 giving Kn0 = 1e-3");
  r.add("lambda0", s.lambda0, "", "lambda0 = GMm/(kT0 R0) (round trip)");
  r.add("kn0", s.kn0, "", "Kn0 = l0/R0 (round trip)");
  r.add("kn_r0", s.kn_r0, "", "Kn(R0) = l0/H0 = lambda0 Kn0");
  r.add("c0", s.c0, "m/s", "speed unit C0 = sqrt(2kT0/m)");
  r.add("v_esc0", s.v_esc0, "m/s", "escape speed at R0");
  r.add("phi00", s.phi00, "s^-1", "rate unit Phi00 = 4 pi R0^2 n0 sqrt(kT0/(2 pi m))");
  r.add("q0", s.q0, "W m^-2", "heat-flux unit q0 = n0 k T0 C0");
  r.add("t_ref", s.t_ref, "s", "time unit R0/C0");
  return sec;
}

Section escape_section(const Species& gas, const ScaledCase& s) {
  Section sec{"collisionless_escape", io::Report("2. Collisionless escape from the source (Kn0 -> infinity)")};
  auto& r = sec.report;
  const double fraction = analytic::collisionless_escape_fraction(s.lambda0);
  r.add("lambda0", s.lambda0, "", "lambda0");
  r.add("phi_over_phi00", fraction, "", "escape fraction Phi/Phi00 = (1+lambda0)e^-lambda0");
  r.add("phi", fraction * s.phi00, "s^-1", "escape rate Phi");
  r.add("mass_rate", fraction * s.phi00 * gas.mass, "kg/s", "mass-loss rate");
  return sec;
}

Section jeans_section(const ScaledCase& s) {
  // A level above the source, in R0, n0, T0, C0 units (the kind of state a DSMC profile provides).
  constexpr double r_level = 1.5, n_level = 1e-2, t_level = 0.9, u_level = 0.02;
  Section sec{"jeans", io::Report("3. Jeans and modified-Jeans escape from a sample level")};
  auto& r = sec.report;
  const double lambda = s.lambda0 / (r_level * t_level);
  const double speed_ratio = u_level / std::sqrt(t_level);
  const double rate = analytic::jeans_rate_over_phi00(r_level, n_level, t_level, s.lambda0);
  const double ratio = analytic::modified_jeans_ratio(lambda, speed_ratio);
  r.add("r", r_level, "R0", "level r");
  r.add("n", n_level, "n0", "density n");
  r.add("T", t_level, "T0", "temperature T");
  r.add("u", u_level, "C0", "bulk radial speed u");
  r.add("lambda", lambda, "", "local Jeans parameter lambda = lambda0/(r T)");
  r.add("phi_jeans_over_phi00", rate, "", "Jeans rate Phi_J/Phi00 = r^2 n sqrt(T) (1+lambda)e^-lambda");
  r.add("phi_jeans", rate * s.phi00, "s^-1", "Jeans rate Phi_J");
  r.add("S", speed_ratio, "", "speed ratio S = u/sqrt(2kT/m)");
  r.add("modified_jeans_ratio", ratio, "", "F_MJ / F_J");
  r.add("phi_modified_jeans_over_phi00", ratio * rate, "", "modified-Jeans rate / Phi00");
  return sec;
}

Section isentropic_section() {
  constexpr analytic::SonicState sonic{1.0, 0.31, 0.62};
  constexpr double lambda0 = 1.0;
  Section sec{"isentropic", io::Report("4. Isentropic outflow (paper Eq. 1) from the sonic state r* = 1, n* = 0.31, "
                                       "T* = 0.62 at lambda0 = 1")};
  auto& r = sec.report;
  const analytic::IsentropicOutflow flow(sonic, lambda0);
  r.add("lambda0", lambda0, "", "lambda0");
  r.add("lambda0_max", analytic::isentropic_lambda0_max(sonic.T), "", "lambda0_max = (10/3) T*/T0");
  r.add("u_star", flow.sonic_speed(), "C0", "sonic speed u* = sqrt(5 T*/6)");
  r.add("bernoulli_over_kT0", flow.bernoulli_over_kT0(), "kT0", "Bernoulli constant (>= 0: reaches infinity)");
  r.add("flux_over_phi00", analytic::sonic_flux_over_emitted(sonic.n, sonic.T), "", "flux n* u* / emitted flux");
  sec.columns = {"r_R0", "n_n0", "u_C0", "T_T0", "Ma"};
  for (double radius : {1.0, 1.5, 2.0, 5.0, 10.0, 40.0}) {
    const auto f = flow.at(radius);
    sec.rows.push_back({f.r, f.n, f.u, f.T, f.mach});
  }
  return sec;
}

Section chapman_enskog_section(const Species& gas) {
  Section sec{"chapman_enskog", io::Report("5. Chapman-Enskog hard-sphere transport of the paper's N2 at T0")};
  auto& r = sec.report;
  const double d = analytic::hard_sphere_diameter(gas.cross_section());
  r.add("diameter", d, "m", "hard-sphere diameter d = sqrt(sigma/pi)");
  r.add("viscosity", analytic::ce_viscosity(gas.mass, d, paper_t0), "Pa s", "viscosity mu at T0");
  r.add("conductivity", analytic::ce_conductivity(gas.mass, d, paper_t0), "W m^-1 K^-1", "conductivity kappa at T0");
  r.add("conductivity_dimensionless", analytic::ce_conductivity_dimensionless(1.0, paper_kn0), "n0 k C0 R0",
        "kappa at T0 for Kn0 = 1e-3");
  return sec;
}

Section collisionless_profile_section(double lambda0) {
  Section sec{"collisionless_profile",
              io::Report("6. Collisionless profile at lambda0 = " + format_number(lambda0) +
                         " (flux 4 pi r^2 n u is conserved: (1+lambda0)e^-lambda0 Phi00)")};
  sec.report.add("lambda0", lambda0, "", "lambda0");
  sec.columns = {"r_R0", "n_n0", "u_C0", "flux_Phi00", "Tpar_T0", "Tperp_T0", "q_q0"};
  for (double radius : {1.0, 1.5, 2.0, 4.0, 10.0}) {
    const auto c = analytic::collisionless_state(lambda0, radius);
    sec.rows.push_back({c.r, c.n, c.u, c.flux, c.T_par, c.T_perp, c.q});
  }
  return sec;
}

Section dsmc_section(double lambda0, bool& steady) {
  dsmc::RunConfig config;
  config.lambda0 = lambda0;
  config.collisions = false;
  config.kn0 = 1;  // only shapes the mesh without collisions
  config.r1 = 4;
  config.particles_per_cell = 300;
  config.target_error = 0.03;
  config.batch_time = 2;
  config.threads = 2;
  dsmc::Simulation sim(config);
  const auto s = sim.run();
  steady = s.steady;
  const double expect = analytic::collisionless_escape_fraction(lambda0);
  Section sec{"dsmc", io::Report("7. A small collisionless DSMC run (kinescape run --lambda0 " + format_number(lambda0) +
                                 " --kn0 1 --collisions off --r1 4 ...) against (1+lambda0)e^-lambda0")};
  auto& r = sec.report;
  r.add("lambda0", lambda0, "", "lambda0");
  r.add("r1", sim.config().r1, "R0", "outer boundary R1");
  r.add("steady", s.steady ? "yes" : "no", "steady state reached");
  r.add("phi_over_phi00", s.phi, "", "Phi/Phi00 (DSMC)");
  r.add("phi_over_phi00_err", s.phi_err, "", "its standard error (batch means)");
  r.add("phi_analytic", expect, "", "(1+lambda0)e^-lambda0");
  r.add("deviation_sigma", s.phi_err > 0 ? (s.phi - expect) / s.phi_err : 0.0, "sigma", "(DSMC - analytic) / error");
  r.add("batches", s.batches, "", "sampling batches");
  r.add("particle_steps", s.particle_steps, "", "particle-steps");
  r.add("wall_seconds", s.wall_seconds, "s", "wall time");
  return sec;
}

}  // namespace

int run_demo(int argc, char** argv) {
  po::options_description opts;  // no options of its own
  po::variables_map vm;
  if (!parse(argc, argv,
             "Usage: kinescape demo [--json]\n"
             "  A tour of a few seconds: the paper's N2 set-up (lambda0 = 10, Kn0 = 1e-3) in SI, collisionless,\n"
             "  Jeans and modified-Jeans escape, isentropic outflow, Chapman-Enskog conductivity, the\n"
             "  collisionless profile, and a small collisionless DSMC run against its exact escape rate.",
             opts, vm))
    return exit_ok;

  const Species& gas = find_species("N2-paper");
  const auto body = physical_for(paper_lambda0, paper_kn0, gas.mass, gas.cross_section(), paper_t0, paper_r0);
  const auto scaled = scale({body.gm, paper_r0, paper_t0, body.n0, gas.mass, gas.cross_section()});

  constexpr double dsmc_lambda0 = 2.0;
  bool steady = false;
  std::vector<Section> sections;
  sections.push_back(scaling_section(gas, scaled, body));
  sections.push_back(escape_section(gas, scaled));
  sections.push_back(jeans_section(scaled));
  sections.push_back(isentropic_section());
  sections.push_back(chapman_enskog_section(gas));
  sections.push_back(collisionless_profile_section(dsmc_lambda0));
  sections.push_back(dsmc_section(dsmc_lambda0, steady));

  if (vm.count("json")) {
    nlohmann::ordered_json j;
    for (const auto& s : sections) j[s.key] = s.to_json();
    std::cout << j.dump(2) << '\n';
  } else {
    for (std::size_t i = 0; i < sections.size(); ++i) {
      if (i > 0) std::cout << '\n';
      sections[i].print(std::cout);
    }
  }
  return steady ? exit_ok : exit_not_steady;
}

}  // namespace kinescape::cli
