#include "kinescape/io/run_output.hpp"

#include "kinescape/analytic/exobase.hpp"
#include "kinescape/analytic/jeans.hpp"
#include "kinescape/error.hpp"
#include "kinescape/version.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace kinescape::io {

namespace {

struct Sampled {
  std::vector<double> r, n, T, u;
};

/// Cells that hold molecules (profiles are undefined elsewhere).
Sampled occupied(const dsmc::Profile& p) {
  Sampled s;
  for (std::size_t c = 0; c < p.size(); ++c)
    if (p.n[c] > 0 && p.T[c] > 0) {
      s.r.push_back(p.r[c]);
      s.n.push_back(p.n[c]);
      s.T.push_back(p.T[c]);
      s.u.push_back(p.u[c]);
    }
  return s;
}

double interpolate(const std::vector<double>& x, const std::vector<double>& y, double at) {
  const auto k = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), at) - x.begin());
  if (k == 0) return y.front();
  if (k >= x.size()) return y.back();
  const double f = (at - x[k - 1]) / (x[k] - x[k - 1]);
  return y[k - 1] + f * (y[k] - y[k - 1]);
}

void write_atomically(const std::filesystem::path& path, const std::string& text) {
  const auto tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw InputError("cannot write '" + tmp + "'");
    out << text;
  }
  std::filesystem::rename(tmp, path);
}

std::string format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

}  // namespace

nlohmann::ordered_json run_record(const dsmc::Simulation& sim, const dsmc::RunSummary& s) {
  const auto& cfg = sim.config();
  nlohmann::ordered_json j;
  j["lambda0"] = cfg.lambda0;
  j["kn0"] = cfg.kn0;
  j["r1"] = cfg.r1;
  j["seed"] = cfg.seed;
  j["threads"] = cfg.threads;
  j["steady"] = s.steady;
  j["steady_reason"] = s.steady_reason;
  j["known_bias"] = cfg.known_bias();  // empty unless the options are known to bias the result
  j["phi_over_phi00"] = s.phi;
  j["phi_over_phi00_err"] = s.phi_err;
  j["energy_escape"] = s.energy_escape;
  j["energy_escape_err"] = s.energy_escape_err;
  j["escape_estimator"] = s.estimator;
  if (cfg.escape_probes > 0) {
    j["probe_note"] = s.probe_note;
    j["probe_radius"] = s.probe_radius;
    j["phi_direct_over_phi00"] = s.phi_direct;
    j["phi_direct_over_phi00_err"] = s.phi_direct_err;
    j["probe_minus_direct"] = s.probe_difference;
    j["probe_minus_direct_err"] = s.probe_difference_err;
    j["probe_launches"] = s.probes.launches;
    j["probe_escapes"] = s.probes.escapes;
    j["probe_steps"] = s.probes.steps;
    j["probe_splits"] = s.probes.splits;
    j["probe_splits_cut"] = s.probes.split_cut;
    j["probe_launch_splits_max"] = s.probes.most_splits;
    j["probe_age_roulettes"] = s.probes.aged;
    j["probe_clamped_collisions"] = s.probes.clamped;
    j["probe_stretched_steps"] = s.probes.stretched;
    // Phi's relative error split in two: the probes' own noise (launches independent given the gas) and the rest,
    // the gas's fluctuation, which more probes cannot shrink.
    if (s.probes.score > 0 && s.phi > 0) {
      const double noise = std::sqrt(s.probes.score2) / s.probes.score, total = s.phi_err / s.phi;
      j["probe_noise_rel"] = noise;
      j["probe_gas_fluctuation_rel"] = std::sqrt(std::max(0.0, total * total - noise * noise));
    }
  }
  const Sampled sp = occupied(sim.profile());
  if (sp.r.size() >= 2) {
    const auto exo = analytic::find_exobase(sp.r, sp.n, sp.T, cfg.lambda0, cfg.kn0);
    j["exobase"] = exo.describe();
    if (exo.found) {
      j["r_exo"] = exo.r;
      j["lambda_exo"] = exo.lambda;
      j["phi_jeans_over_phi00"] = analytic::jeans_rate_over_phi00(exo.r, exo.n, exo.T, cfg.lambda0);
      j["phi_modified_jeans_over_phi00"] =
          analytic::modified_jeans_rate_over_phi00(exo.r, exo.n, exo.T, interpolate(sp.r, sp.u, exo.r), cfg.lambda0);
    } else {
      j["r_exo"] = nullptr;
      j["phi_jeans_over_phi00"] = nullptr;
    }
  }
  j["n_emitted"] = s.n_emitted;
  j["n_escaped"] = s.n_escaped;
  j["n_absorbed"] = s.n_absorbed;
  j["particle_steps"] = s.particle_steps;
  j["collisions"] = s.collisions;
  j["time_transient"] = s.time_transient;
  j["time_warmup"] = s.time_warmup;
  j["time_sampling"] = s.time_sampling;
  j["batches"] = s.batches;
  j["batch_autocorrelation"] = s.batch_autocorrelation;
  j["batch_drift"] = s.batch_drift;
  j["batch_drift_err"] = s.batch_drift_err;
  j["sampling_restarts"] = s.sampling_restarts;
  j["dt"] = s.dt;
  j["dt_over_collision_time"] = std::isfinite(s.dt_collision_time) ? s.dt / s.dt_collision_time : 0.0;
  j["weight"] = s.weight;
  j["dt_max"] = s.dt_max;
  j["step_levels_used"] = s.step_levels_used;
  j["weight_zones_used"] = s.weight_zones_used;
  j["weight_zone_radius"] = s.weight_zone_radius;
  j["cells"] = s.cells;
  j["molecules_final"] = s.molecules_final;
  j["max_separation_over_mfp"] = s.max_separation_over_mfp;
  j["flux_max_deviation_transient"] = s.flux_max_deviation;
  j["wall_seconds"] = s.wall_seconds;
  j["config"] = cfg.to_json();
  j["kinescape_version"] = version;
  j["git_revision"] = git_revision;
  j["engine_digest"] = engine_digest;
  j["compiler"] = compiler;
  j["boost_version"] = boost_version;
  return j;
}

void write_run_outputs(const std::string& dir, const dsmc::Simulation& sim, const dsmc::RunSummary& s) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  const auto& cfg = sim.config();
  const auto& p = sim.profile();
  std::string text = "# kinescape DSMC profile: lambda0 = " + format("%.10g", cfg.lambda0) +
                     ", Kn0 = " + format("%.10g", cfg.kn0) + ", R1 = " + format("%.10g", cfg.r1) +
                     ", seed = " + std::to_string(cfg.seed) + ", threads = " + std::to_string(cfg.threads) +
                     "\n# units: r in R0, n in n0, u in C0 = sqrt(2kT0/m), T in T0, q in n0 k T0 C0, flux "
                     "4 pi r^2 n u in Phi00; *_err are batch-mean standard errors\n"
                     "# r_R0 n_n0 u_C0 T_T0 Tpar_T0 Tperp_T0 Ma q_q0 flux_Phi00 dr_R0 n_err flux_err molecules\n";
  for (std::size_t c = 0; c < p.size(); ++c) {
    if (!(p.n[c] > 0)) continue;
    char line[512];
    std::snprintf(line, sizeof line, "%.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.6g %.6g %.6g\n", p.r[c],
                  p.n[c], p.u[c], p.T[c], p.T_par[c], p.T_perp[c], p.mach[c], p.q[c], p.flux[c], p.dr[c],
                  sim.density_error()[c], sim.flux_error()[c], p.molecules[c]);
    text += line;
  }
  write_atomically(fs::path(dir) / "profile.dat", text);

  for (const auto& h : sim.histograms()) {
    double total = 0;
    for (double c : h.counts) total += c;
    std::string t = "# distribution of v_par/C0 at r = " + format("%.6g", h.radius) +
                    " R0 (normalised: sum f dv = 1), lambda0 = " + format("%.10g", cfg.lambda0) +
                    ", Kn0 = " + format("%.10g", cfg.kn0) + "\n# v_C0 f count\n";
    for (std::size_t b = 0; b < h.counts.size(); ++b) {
      char line[128];
      const double v = h.v_min + (static_cast<double>(b) + 0.5) * h.bin_width();
      std::snprintf(line, sizeof line, "%.6g %.9g %.0f\n", v, total > 0 ? h.counts[b] / (total * h.bin_width()) : 0.0,
                    h.counts[b]);
      t += line;
    }
    write_atomically(fs::path(dir) / ("vdf_r" + format("%g", h.radius) + ".dat"), t);
  }
  // The batch series behind Phi's error bar, so a drift across the sampling is there to see.
  const std::vector<double>& direct = sim.direct_batches().values;  // empty without escape probes
  std::string batches = "# kinescape sampling batches (batch means give Phi's error bar), lambda0 = " +
                        format("%.10g", cfg.lambda0) + ", Kn0 = " + format("%.10g", cfg.kn0) +
                        "\n# batch t_end_R0C0 phi_Phi00 energy_escape";
  if (!direct.empty()) batches.append(" phi_direct_Phi00 (phi and energy from escape probes)");
  batches.append("\n");
  for (std::size_t b = 0; b < sim.batch_end_times().size(); ++b) {
    batches += std::to_string(b) + " " + format("%.9g", sim.batch_end_times()[b]) + " " +
               format("%.9g", sim.phi_batches().values[b]) + " " + format("%.9g", sim.energy_batches().values[b]);
    if (!direct.empty()) batches.append(" ").append(format("%.9g", direct[b]));
    batches.append("\n");
  }
  write_atomically(fs::path(dir) / "batches.dat", batches);
  write_atomically(fs::path(dir) / "run.json", run_record(sim, s).dump(2) + "\n");
}

}  // namespace kinescape::io
