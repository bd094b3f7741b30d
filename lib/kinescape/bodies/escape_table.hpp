#pragma once
// The escape-rate table: Phi/Phi00 of hard-sphere DSMC runs on a (lambda0, Kn0) grid, with the energy
// escape rate, the nominal exobase and the Jeans rate there, each from the runs' run.json. Stored as a
// gnuplot-ready text file (table.dat) with '#' provenance lines; interpolated bilinearly in
// (lambda0, log10 Kn0) of ln(Phi/Phi00), with the interpolation error estimated from the curvature.
// Dimensionless: rates in Phi00, energy rate in Phi00 k T0, radii in R0.
#include "kinescape/analytic/exobase.hpp"
#include "kinescape/dsmc/run_config.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <iosfwd>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace kinescape::bodies {

/// One grid point: a run, or several runs of the same (lambda0, Kn0) combined.
struct TablePoint {
  double lambda0 = 0, kn0 = 0;
  double phi = 0, phi_err = 0;        ///< Phi/Phi00 and its standard error
  double energy = 0, energy_err = 0;  ///< energy escape rate at infinity / (Phi00 k T0)
  double r_exo = 0;                   ///< nominal exobase (R0); NaN when the run found none
  double phi_jeans = 0;               ///< Jeans rate at r_exo / Phi00; NaN when no exobase
  bool steady = false;                ///< every run reached steady state
  int runs = 1;
  std::vector<std::string> sources;   ///< run directories (relative to the table's directory when inside it)
};

/// DIR/run.json (InputError naming the file when it cannot be read or parsed).
nlohmann::json read_run_json(const std::filesystem::path& dir);

/// Why a run's configuration is known to bias its result (RunConfig::known_bias of its config, so a run made
/// before the bias was known is judged by today's rules); empty when there is none.
std::string known_bias_of_run(const nlohmann::json& run);
/// What decides a run's random history (its physics, numerics and seed, without the run controls): two runs
/// with the same one repeat each other's history, at least at its start.
nlohmann::json trajectory_of_run(const nlohmann::json& run);

/// The point of one run.json; source names it. Refuses runs that are not collisional hard spheres
/// (the table's gas) and records missing keys as InputError naming the source.
TablePoint point_from_run(const nlohmann::json& run, const std::string& source);

/// Runs of the same (lambda0, Kn0) combined by inverse-variance weighting of Phi (and of the energy rate
/// by its own errors); r_exo and the Jeans rate are averaged with Phi's weights. Needs non-zero errors.
TablePoint combine(std::span<const TablePoint> runs);

/// Rectangular sub-grid of the table (sorted axes; index[i][j] is the point at lambda0[i], kn0[j]): the rows the
/// regime boundaries are read along. Interpolation does not need it (it uses any complete cell).
struct Grid {
  std::vector<double> lambda0, kn0;
  std::vector<std::vector<std::size_t>> index;
};

/// Table value at (lambda0, Kn0) and its error budget. Errors are one standard deviation of Phi/Phi00.
struct Interpolation {
  double phi = 0;            ///< Phi/Phi00
  double stat_err = 0;       ///< the corners' statistical errors propagated through the interpolation
  double interp_err_lambda0 = 0;  ///< interpolation error from the curvature along lambda0; NaN: grid too coarse
  double interp_err_kn0 = 0;      ///< likewise along log10 Kn0
  double err = 0;            ///< stat_err and the estimable interpolation errors in quadrature
  double phi_jeans = 0;      ///< Jeans rate at the nominal exobase / Phi00, interpolated likewise; NaN if a corner has none
  double energy = 0;         ///< energy escape rate / (Phi00 k T0), interpolated likewise
  bool steady = true;        ///< every corner was steady
  /// A corner above the isentropic limit (subsonic outflow) has no exobase inside its run's domain: the exit rule at
  /// R1 then acts as an exobase placed too low, and its rate reads low (R1 = 12 by 23% at lambda0 = 2.5, 8% at 3,
  /// Kn0 = 0.01; paper.md, "R1 check").
  bool exobase_beyond_r1 = false;
};

/// The table as stored in table.dat.
class EscapeTable {
 public:
  std::vector<TablePoint> points;
  std::vector<std::string> provenance;  ///< one line each, without the leading "# provenance: "

  /// Parses table text; source names it in messages.
  static EscapeTable parse(std::istream& in, const std::string& source);
  /// Reads the table file at path (InputError when it cannot be read).
  static EscapeTable read(const std::string& path);
  /// Writes the text parse() reads: '#' header and provenance, one row per point sorted by (lambda0, Kn0).
  void write(std::ostream& out) const;
  /// Writes to path atomically (a temporary file renamed over it).
  void write(const std::string& path) const;

  /// The point at (lambda0, Kn0) (relative tolerance 1e-9), or nullptr.
  const TablePoint* find(double lambda0, double kn0) const;
  /// The smallest and largest lambda0 of any point ((inf, -inf) for an empty table): beyond the largest only the
  /// Jeans extrapolation is offered.
  std::pair<double, double> lambda0_range() const;
  /// Inserts p, replacing a point at the same (lambda0, Kn0).
  void insert(TablePoint p);

  /// The rectangular grid: starting from every lambda0 and Kn0 present, the axis value with the largest
  /// fraction of missing points is dropped until none is missing.
  Grid grid() const;
  /// Bilinear interpolation in (lambda0, log10 Kn0) of ln(Phi/Phi00) in the cell of the table's points that holds
  /// the point: bracketed along Kn0 over every Kn0 present, then along lambda0 over the rows holding both Kn0
  /// corners (else the other way round), so the table need not be rectangular. Outside the points' range, in no
  /// complete cell (the missing corners are named), or at a corner with Phi <= 0 -> InputError.
  Interpolation interpolate(double lambda0, double kn0) const;

 private:
  std::string source_;  // the file it was read from; empty when built in memory
  std::string name() const { return source_.empty() ? "escape table" : "escape table " + source_; }
};

/// Adds the runs in run_dirs (each holding run.json) to the table whose file lies in table_dir: the row
/// of each touched grid point becomes the combination of every run it lists, re-read from disk. Of a new run and
/// one the row held that repeat one history (trajectory_of_run) the one with the smaller error stays; two new
/// ones that repeat each other are an InputError.
/// Returns one line per touched point saying what was done.
std::vector<std::string> add_runs(EscapeTable& table, std::span<const std::string> run_dirs,
                                  const std::string& table_dir);

/// The run.json in dir if it was made with config (compared after resolve(), ignoring threads and max_time,
/// which change neither the physics nor the numerics) by this engine (same engine_digest) and reached its
/// target error; else nothing.
std::optional<nlohmann::json> reusable_run(const std::string& dir, dsmc::RunConfig config);

/// Nominal exobase of the isothermal (T0) hydrostatic atmosphere of lambda0, Kn0: the lowest r in
/// [1, 1000] R0 where l = Kn0/n reaches min(H, r). found = false when it is not reached there.
analytic::Exobase barometric_exobase(double lambda0, double kn0);

/// Jeans-based estimate beyond the table's largest lambda0 (only when the caller explicitly allows it).
struct JeansExtrapolation {
  double phi = 0;            ///< Jeans rate at the barometric exobase / Phi00
  double err = 0;            ///< phi times the largest |Phi/Phi_Jeans - 1| of the edge points read (and of edge_ratio)
  analytic::Exobase exobase;
  double edge_lambda0 = 0;   ///< the table's largest lambda0
  double edge_kn0 = 0;       ///< Kn0 the edge ratio was read at (clamped to the table)
  double edge_ratio = 0;     ///< Phi / Phi_Jeans(exobase) at the edge; NaN if the edge has no exobase
  std::string warning;       ///< one line for the user
};

/// The labelled Jeans extrapolation at lambda0 > the table's largest lambda0 (InputError otherwise, or when
/// the isothermal atmosphere has no exobase below 1000 R0).
JeansExtrapolation jeans_extrapolation(const EscapeTable& table, double lambda0, double kn0);

}  // namespace kinescape::bodies
