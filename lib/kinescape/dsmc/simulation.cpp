#include "kinescape/dsmc/simulation.hpp"

#include "kinescape/analytic/barometric.hpp"
#include "kinescape/constants.hpp"
#include "kinescape/dsmc/boundary.hpp"
#include "kinescape/dsmc/source.hpp"
#include "kinescape/error.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <string>
#include <tuple>

namespace kinescape::dsmc {

namespace {

constexpr std::size_t subwindows_per_window = 8;
constexpr int flux_groups = 8;
constexpr std::uint32_t dead = 0xffffffffu;

double cbar(double T) { return 2 * std::sqrt(T / constants::pi); }  // mean speed, C0

/// Initial density estimate: barometric where gravity binds the gas, capped by the 1/r^2 decay of an
/// outflow; an overestimate, so the first mesh is fine enough everywhere.
double estimated_density(double lambda0, double r) {
  return std::min(analytic::barometric_density(lambda0, r), 1.0 / (r * r));
}

}  // namespace

double BatchSeries::mean() const {
  return values.empty() ? 0.0 : std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

void BatchSeries::Sums::add(double y) {
  sum += y;
  sum_sq += y * y;
  ++count;
}

double BatchSeries::Sums::sample_error() const {
  const double m = sum / count;
  return std::sqrt(std::max(sum_sq - count * m * m, 0.0) / (count - 1) / count);
}

void BatchSeries::clear() {
  values.clear();
  forget();
}

void BatchSeries::forget() const {
  seen_ = 0;
  shift_ = lag_sum_ = 0;
  sums_ = {};
  blocks_.clear();
}

void BatchSeries::catch_up() const {
  if (values.size() < seen_) forget();  // shortened behind our back: start again
  if (seen_ == 0 && !values.empty()) shift_ = values.front();
  for (; seen_ < values.size(); ++seen_) {
    const double y = values[seen_] - shift_;
    if (seen_ > 0) lag_sum_ += y * (values[seen_ - 1] - shift_);
    sums_.add(y);
    const std::size_t n = seen_ + 1;
    for (auto& b : blocks_) {
      b.partial += y;
      if (n % b.length == 0) {
        b.means.add(b.partial / static_cast<double>(b.length));
        b.partial = 0;
      }
    }
    // A block length's first block is everything so far.
    if (n == std::size_t{2} << blocks_.size()) {
      blocks_.push_back({n, 0, {}});
      blocks_.back().means.add(sums_.sum / static_cast<double>(n));
    }
  }
}

double BatchSeries::standard_error() const {
  if (values.size() < 2) return INFINITY;
  catch_up();
  // Batches that remember their predecessor (lag-1 autocorrelation rho > 0: the escape count at R1 lags the
  // source by a transit, and slow fluctuations of the atmosphere span batches) carry less information than
  // independent ones; the AR(1) factor sqrt((1 + rho) / (1 - rho)) restores the error of the mean. rho is
  // capped at 0.9 (its estimate from ten batches is itself uncertain by ~0.3).
  const double rho = std::clamp(lag1_autocorrelation(), 0.0, 0.9);
  double error = sums_.sample_error() * std::sqrt((1 + rho) / (1 - rho));
  // Correlations longer than one batch (cell-local steps: blocked errors up to twice the AR(1) one, paper.md
  // "Long sampling") show in the means of longer blocks: the largest blocked error over blocks of 2, 4, 8 ...
  // batches while at least min_blocks of them remain (fewer make the error itself too uncertain).
  constexpr double min_blocks = 12;
  for (const auto& b : blocks_)
    if (b.means.count >= min_blocks) error = std::max(error, b.means.sample_error());
  return error;
}

std::pair<double, double> BatchSeries::half_difference() const {
  const auto half = static_cast<std::ptrdiff_t>(values.size() / 2);
  BatchSeries first, second;
  first.values.assign(values.begin(), values.begin() + half);
  second.values.assign(values.begin() + half, values.end());
  return {second.mean() - first.mean(), std::hypot(first.standard_error(), second.standard_error())};
}

double BatchSeries::lag1_autocorrelation() const {
  if (values.size() < 3) return 0;
  catch_up();
  // sum (y_i - m)(y_(i+1) - m) over i < n - 1, from the running sums (y_0 = 0 by the shift).
  const double n = sums_.count, m = sums_.sum / n, last = values.back() - shift_;
  const double num = lag_sum_ - m * (2 * sums_.sum - last) + (n - 1) * m * m;
  const double den = sums_.sum_sq - n * m * m;
  return den > 0 ? num / den : 0;
}

Simulation::Simulation(RunConfig config)
    : config_([&] {
        config.resolve();
        return config;
      }()),
      collide_(1 / (std::sqrt(2.0) * config_.kn0), config_.omega, config_.alpha) {
  mover_.gm = config_.lambda0 / 2;
  // A diagnostic that changes no result: phase times for the engine's parallel efficiency (ThreadTeam).
  const char* timing = std::getenv("KINESCAPE_PHASE_TIMES");
  team_ = std::make_unique<ThreadTeam>(config_.threads, timing != nullptr && std::string(timing) == "1");
  for (int t = 0; t < config_.threads; ++t) streams_.push_back(make_stream(config_.seed, static_cast<std::uint64_t>(t) + 1));
  clones_.resize(static_cast<std::size_t>(config_.threads));
  clone_keys_.resize(static_cast<std::size_t>(config_.threads));
  move_tally_.resize(static_cast<std::size_t>(config_.threads));
  // One count per thread and one of the molecules appended after the move (copies and the injected).
  hist_.resize(static_cast<std::size_t>(config_.threads) + 1);
  share_count_.resize(hist_.size());
  count_range_.resize(hist_.size());
  source_stream_ = make_stream(config_.seed, 0);
  probes_ = EscapeProbes(config_.escape_probes, config_.probe_energy_split, config_.collisions, config_.threads,
                         config_.seed);
  build_initial_mesh();
  // Weight: `particles_per_cell` simulated molecules in the first cell at the reference density n0
  // (warmup_split times fewer until the warm-up ends).
  warmup_split_ = config_.warmup_split;
  weight_ = mesh_.volume(0) / config_.particles_per_cell * warmup_split_;
  choose_time_step(nullptr);
  monitor_ = SteadyStateMonitor(subwindows_per_window, weight_ / source_rate);
  if (config_.initial_state == "barometric") fill_barometric();
}

void Simulation::fill_barometric() {
  // Isothermal hydrostatic gas at T0 wherever its mean free path is below the scale height and gravity
  // binds it strongly (local lambda >= 3); the exosphere above fills ballistically within a few R0/C0.
  // (Without the second condition the isothermal law, which tends to n0 exp(-lambda0), would fill the
  // whole domain at lambda0 <= ~6 with far more gas than the cooling outflow holds.)
  const double s = std::sqrt(0.5);  // each velocity component has variance kT0/m = C0^2/2
  double carry = 0;
  for (std::uint32_t c = 0; c < mesh_.cells(); ++c) {
    const double rc = mesh_.center(c);
    const double n = analytic::barometric_density(config_.lambda0, rc);
    if (config_.kn0 / n > rc * rc / config_.lambda0 || config_.lambda0 / rc < 3) break;
    const double expected = n * mesh_.volume(c) / cell_weight_[c] + carry;
    const auto count = static_cast<std::uint32_t>(expected);
    carry = expected - count;
    const double lo3 = std::pow(mesh_.lo(c), 3), hi3 = std::pow(mesh_.hi(c), 3);
    for (std::uint32_t k = 0; k < count; ++k) {
      const double r = std::min(std::cbrt(lo3 + uniform_open(source_stream_) * (hi3 - lo3)), std::nextafter(mesh_.hi(c), 0.0));
      const double vr = s * standard_normal(source_stream_), v1 = s * standard_normal(source_stream_),
                   v2 = s * standard_normal(source_stream_);
      parts_.push_back(std::max(r, mesh_.lo(c)), vr, v1, v2);
      key_.push_back(sort_key(c, parts_.r.back()));
    }
  }
  sort();
}

void Simulation::build_initial_mesh() {
  MeshRules rules;
  rules.lambda0 = config_.lambda0;
  rules.kn0 = config_.kn0;
  rules.r1 = config_.r1;
  rules.mfp_fraction = config_.cell_factor;
  const double l0 = config_.lambda0;
  adopt_mesh(ShellMesh::build(rules, [l0](double r) { return estimated_density(l0, r); }, [](double) { return 1.0; }));
}

void Simulation::adopt_mesh(ShellMesh mesh) {
  mesh_ = std::move(mesh);
  const std::uint32_t cells = mesh_.cells();
  sub_scale_.resize(cells);
  for (std::uint32_t c = 0; c < cells; ++c) sub_scale_[c] = config_.subcells / (mesh_.hi(c) - mesh_.lo(c));
  ntc_.assign(cells, NtcState{collide_.sigma_g(4.0)});
  cell_zone_.assign(cells, 0);  // zones are placed on a mesh, after its levels (place_weight_zones)
  key_.resize(parts_.size());
  for (std::size_t i = 0; i < parts_.size(); ++i) {
    key_[i] = sort_key(mesh_.find(parts_.r[i]), parts_.r[i]);
  }
  window_.reset(cells);
  last_window_.reset(cells);
  sampling_.reset(cells);
  sep_sum_.assign(cells, 0.0);
  sep_count_.assign(cells, 0.0);
  histogram_cells_.clear();
  histograms_.clear();
  for (double radius : config_.vdf_radii) {
    histogram_cells_.push_back(mesh_.find(radius));
    VelocityHistogram h;
    h.radius = radius;
    h.counts.assign(200, 0.0);
    histograms_.push_back(h);
  }
  sort();
}

void Simulation::choose_time_step(const Profile* sampled) {
  // Collision time l / cbar of each cell: from the sampled profile (its cell centres, before the
  // re-adaptation: the nearest sampled cell on either side, the shorter time) or the estimated density.
  // The density likewise (the smaller of the two neighbours', for the molecule count below).
  const std::uint32_t cells = mesh_.cells();
  std::vector<double> tau(cells, INFINITY), density(cells, 0);
  std::vector<double> r_sampled, tau_sampled;
  if (sampled != nullptr)
    for (std::size_t k = 0; k < sampled->size(); ++k) {
      r_sampled.push_back(sampled->r[k]);
      const bool gas = sampled->molecules[k] >= 2 && sampled->T[k] > 0;
      tau_sampled.push_back(gas ? config_.kn0 / (sampled->n[k] * cbar(sampled->T[k])) : INFINITY);
    }
  for (std::uint32_t c = 0; c < cells && config_.collisions; ++c) {
    if (sampled == nullptr) {
      density[c] = estimated_density(config_.lambda0, mesh_.center(c));
      tau[c] = config_.kn0 / (density[c] * cbar(1.0));
      continue;
    }
    const auto hi = static_cast<std::size_t>(std::upper_bound(r_sampled.begin(), r_sampled.end(), mesh_.center(c)) -
                                             r_sampled.begin());
    const std::size_t lo = hi > 0 ? hi - 1 : 0, up = std::min(hi, r_sampled.size() - 1);
    tau[c] = std::min(tau_sampled[lo], tau_sampled[up]);
    density[c] = std::min(sampled->n[lo], sampled->n[up]);
  }
  // Each cell's own limit. In rarefied gas (Kn0 >~ 0.3) the collision time exceeds the time a thermal
  // molecule takes to cross the first cell; the step then follows the cell, as in free molecular flow (a
  // coarser step would let the first cell's gas be sampled only at the steps' instants and blur the source
  // layer). Collisionless: orbits are exact at any step (the mover sub-steps); the step only sets how
  // finely a cell is sampled: a thermal molecule crosses it in about 1/step_factor steps.
  std::vector<double> allowed(cells);
  for (std::uint32_t c = 0; c < cells; ++c) {
    const double width = mesh_.hi(c) - mesh_.lo(c);
    allowed[c] = config_.collisions ? std::min(config_.step_factor * tau[c], width) : config_.step_factor * width;
  }
  // A heavier level holds fewer molecules (in a collisional gas about n / n0 times particles_per_cell):
  // where the gas is collisional (l < r) a cell keeps at least particles_per_cell / 3 of the final weight,
  // so collision partners stay plentiful; the exosphere's cells are free.
  const double final_weight = weight_ / warmup_split_;
  std::vector<int> count_limit(cells, config_.step_levels - 1);
  for (std::uint32_t c = 0; c < cells; ++c) {
    if (!(density[c] > 0) || config_.kn0 / density[c] >= mesh_.center(c)) continue;
    const double ratio = density[c] * mesh_.volume(c) / final_weight / (config_.particles_per_cell / 3);
    count_limit[c] = ratio >= 1 ? static_cast<int>(std::floor(std::log2(ratio))) : 0;
  }
  // The shortest collision time: over the sampled cells themselves, or at R0 at density n0 (before any sample).
  dt_collision_time_ = INFINITY;
  if (config_.collisions) {
    for (double t : tau_sampled) dt_collision_time_ = std::min(dt_collision_time_, t);
    if (!std::isfinite(dt_collision_time_)) dt_collision_time_ = config_.kn0 / cbar(1.0);
  }
  // The global step: the shortest collision time anywhere, capped by the first cell's crossing.
  dt_ = config_.collisions ? std::min(config_.step_factor * dt_collision_time_, allowed[0]) : allowed[0];
  // Levels: the largest 2^k a cell allows, made non-decreasing outward (a cell never steps longer than
  // any cell above it allows), so each level is one contiguous range of cells.
  cell_level_.assign(cells, 0);
  int above = config_.step_levels - 1;
  for (std::uint32_t c = cells; c-- > 0;) {
    const int own = allowed[c] > dt_ ? static_cast<int>(std::floor(std::log2(allowed[c] / dt_))) : 0;
    above = std::min({above, own, count_limit[c]});
    cell_level_[c] = static_cast<std::uint8_t>(above);
  }
  apply_levels();
}

void Simulation::apply_levels() {
  const std::uint32_t cells = mesh_.cells();
  cell_weight_.resize(cells);
  zone_factor_.resize(cells);
  for (std::uint32_t c = 0; c < cells; ++c) {
    zone_factor_[c] = std::ldexp(1.0, -cell_zone_[c]);
    cell_weight_[c] = weight_ * static_cast<double>(1u << cell_level_[c]) * zone_factor_[c];
  }
  // partition_threads()'s per-cell factors (it runs every step, on one thread).
  cell_move_cost_.resize(cells);
  cell_pair_factor_.resize(cells);
  for (std::uint32_t c = 0; c < cells; ++c) {
    cell_move_cost_[c] = move_cost(c);
    cell_pair_factor_[c] = 0.5 * cell_dt(c) * cell_weight_[c] / mesh_.volume(c);
  }
  level_begin_cell_.assign(static_cast<std::size_t>(config_.step_levels) + 1, cells);
  for (std::uint32_t c = cells; c-- > 0;)
    for (int k = 0; k <= cell_level_[c]; ++k) level_begin_cell_[static_cast<std::size_t>(k)] = c;
}

void Simulation::inject() {
  // The flux weight weight / dt is the same at every level, so the count per step is; the emission instant
  // falls within the step of the source cell.
  const double expected = source_rate * dt_ / weight_ + inject_carry_;
  const double dt_source = cell_dt(0);
  const auto count = static_cast<std::size_t>(expected);
  inject_carry_ = expected - static_cast<double>(count);
  for (std::size_t k = 0; k < count; ++k) {
    auto v = emit_velocity(source_stream_);
    // Emitted at a uniformly random instant of the step, so no artificial layer forms at R0.
    double r = 1.0, vr = v.vr;
    const double scale = mover_.advance(r, vr, v.vt1 * v.vt1 + v.vt2 * v.vt2, uniform_open(source_stream_) * dt_source);
    double vt = std::sqrt(v.vt1 * v.vt1 + v.vt2 * v.vt2) * scale;
    const Fate fate = apply_boundaries(r, vr, vt, mesh_.r1(), mover_.gm);
    emitted_ += 1;
    const bool crossed = probing() && fate != Fate::absorbed && r >= probes_.radius();
    if (fate == Fate::absorbed) {
      absorbed_ += 1;
      continue;
    }
    if (fate == Fate::escaped) {
      escaped_ += 1;
      window_escaped_ += 1;
      const double e = vr * vr + vt * vt - 2 * mover_.gm / r;
      escaped_energy_ += e;
      window_energy_ += e;
      if (crossed) probes_.launches(0).push_back({r, vr, vt, 0});
      continue;
    }
    // A reflection at R1 rescales v_t once more (to the mirrored radius).
    const double vt_emitted = std::sqrt(v.vt1 * v.vt1 + v.vt2 * v.vt2);
    const double f = vt_emitted > 0 ? vt / vt_emitted : 0.0;
    const std::uint32_t c = mesh_.locate(r);
    for (int copy = 0; copy < (1 << cell_zone_[c]); ++copy) {  // past the source cell: its zone's weight
      parts_.push_back(r, vr, v.vt1 * f, v.vt2 * f);
      key_.push_back(sort_key(c, r));
    }
    if (crossed) probes_.launches(0).push_back({r, vr, v.vt1 * f, v.vt2 * f});
  }
}

void Simulation::move_molecules(int t, const ThreadSplit& split, std::size_t n) {
  const double r1 = mesh_.r1();
  const auto S = static_cast<std::uint32_t>(config_.subcells);
  const double launch_radius = probing() ? probes_.radius() : INFINITY;  // no launches when not probing
  const bool zoned = cell_zone_.back() > 0;
  const auto [begin, end] = thread_range(split, t, n);
  double my_esc = 0, my_esc_energy = 0, my_abs = 0;  // per thread, written back once (no false sharing)
  auto& launches = probes_.launches(t);
  auto& clones = clones_[static_cast<std::size_t>(t)];
  auto& clone_keys = clone_keys_[static_cast<std::size_t>(t)];
  clones.resize(0);
  clone_keys.clear();
  // With weight zones: the cell molecule i starts the step in, which sets its weight (followed along the
  // cell-ordered molecules).
  std::uint32_t from = zoned && begin < end ? cell_of_index(begin) : 0;
  double z = 1;  // its zone factor
  // Molecule i left the domain (escaped at R1 or absorbed at R0) at (r, vr, vt).
  const auto leaves = [&](std::size_t i, Fate fate, double r, double vr, double vt) {
    if (fate == Fate::escaped) {
      my_esc += z;
      my_esc_energy += z * (vr * vr + vt * vt - 2 * mover_.gm / r);
      if (parts_.r[i] < launch_radius && r >= launch_radius)  // crossed r_b and R1 in one step
        launches.push_back({r, vr, vt, 0});
    } else {
      my_abs += z;
    }
    key_[i] = dead;
  };
  for (std::size_t level = 0; level + 1 < level_begin_cell_.size(); ++level) {
    // The molecules are sorted by cell (the last sort), so a level is one index range.
    const std::size_t level_lo = std::max<std::size_t>(begin, offsets_[level_begin_cell_[level] * S]);
    const std::size_t level_hi = std::min<std::size_t>(end, offsets_[level_begin_cell_[level + 1] * S]);
    const double dt = dt_ * static_cast<double>(1u << level);
    // The orbits of a block first, then the boundaries, cells and keys of its molecules: see advance_many().
    constexpr std::size_t block = 256;
    double r_new[block], vr_new[block], scale_new[block];
    for (std::size_t i = level_lo; i < level_hi; ++i) {
      const std::size_t k = (i - level_lo) % block;
      if (k == 0)
        mover_.advance_many(std::min(block, level_hi - i), dt, &parts_.r[i], &parts_.vr[i], &parts_.vt1[i],
                            &parts_.vt2[i], r_new, vr_new, scale_new);
      if (zoned) {
        while (offsets_[(from + 1) * S] <= i) ++from;
        z = zone_factor_[from];
      }
      double r = r_new[k], vr = vr_new[k], scale = scale_new[k];
      const auto vt2 = [&] { return parts_.vt1[i] * parts_.vt1[i] + parts_.vt2[i] * parts_.vt2[i]; };
      if (!(r >= 1 && r < r1)) {  // left the domain through a boundary (the rare case)
        double vt = std::sqrt(vt2()) * scale;
        const double vt_moved = vt;
        const Fate fate = apply_boundaries(r, vr, vt, r1, mover_.gm);
        if (fate != Fate::stays) {
          leaves(i, fate, r, vr, vt);
          continue;
        }
        if (vt_moved > 0) scale *= vt / vt_moved;  // reflected at R1: v_t follows the mirrored radius
      }
      std::uint32_t cell = mesh_.locate(r);
      if (cell_level_[cell] != level) {  // only with cell-local steps, and only at a level boundary
        r = parts_.r[i];
        vr = parts_.vr[i];
        const double vt_start = std::sqrt(vt2());
        double vt = vt_start;
        const Fate fate = cross_level(r, vr, vt, static_cast<int>(level), cell_level_[cell], streams_[t]);
        if (fate != Fate::stays) {
          leaves(i, fate, r, vr, vt);
          continue;
        }
        scale = vt_start > 0 ? vt / vt_start : 1.0;
        cell = mesh_.locate(r);
      }
      if (r >= launch_radius && parts_.r[i] < launch_radius)
        launches.push_back({r, vr, parts_.vt1[i] * scale, parts_.vt2[i] * scale});
      parts_.r[i] = r;
      parts_.vr[i] = vr;
      parts_.vt1[i] *= scale;
      parts_.vt2[i] *= scale;
      key_[i] = sort_key(cell, r);
      if (zoned && cell_zone_[cell] != cell_zone_[from]) {
        // Into a lighter zone: 2^dk - 1 copies join it; into a heavier one: kept with probability 2^dk.
        const int dk = cell_zone_[cell] - cell_zone_[from];
        if (dk > 0) {
          for (int copy = 1; copy < (1 << dk); ++copy) {
            clones.push_back(r, vr, parts_.vt1[i], parts_.vt2[i]);
            clone_keys.push_back(key_[i]);
          }
        } else if (uniform_open(streams_[t]) >= std::ldexp(1.0, dk)) {
          key_[i] = dead;
        }
      }
    }
  }
  move_tally_[static_cast<std::size_t>(t)] = {my_esc, my_esc_energy, my_abs, n};
  count_keys(t, split, begin, end);  // the sort's count, while the keys are in this core's cache
}

void Simulation::finish_move() {
  for (const MoveTally& m : move_tally_) {
    escaped_ += m.escaped;
    window_escaped_ += m.escaped;
    escaped_energy_ += m.energy;
    window_energy_ += m.energy;
    absorbed_ += m.absorbed;
  }
  particle_steps_ += static_cast<double>(move_tally_.front().molecules);
  if (cell_zone_.back() == 0) return;
  for (std::size_t t = 0; t < clones_.size(); ++t) {  // the copies in thread order: deterministic for a thread count
    parts_.append(clones_[t]);
    key_.insert(key_.end(), clone_keys_[t].begin(), clone_keys_[t].end());
  }
}

void Simulation::keys_from_order() {
  const auto keys = static_cast<std::uint32_t>(offsets_.size()) - 1;
  key_.resize(offsets_[keys]);
  for (std::uint32_t k = 0; k < keys; ++k) std::fill(key_.begin() + offsets_[k], key_.begin() + offsets_[k + 1], k);
}

std::uint32_t Simulation::cell_of_index(std::size_t i) const {
  const auto key = std::upper_bound(offsets_.begin(), offsets_.end(), static_cast<std::uint32_t>(i)) - offsets_.begin() - 1;
  return static_cast<std::uint32_t>(key) / static_cast<std::uint32_t>(config_.subcells);
}

void Simulation::place_weight_zones(const Profile& sampled) {
  // The first cell of the sampled profile with l >= depth H: the lightest zone from there on; below it
  // zone k where n < n_top weight_zones / 2^k, never decreasing outward, so a collisional cell keeps about
  // the molecules it had and the region where escapes have their last collisions gains weight_zones times more.
  const int top = static_cast<int>(std::lround(std::log2(config_.weight_zones)));
  if (top == 0) return;
  const auto scale_height = [&](std::size_t k) {
    return config_.lambda0 > 0 && sampled.T[k] > 0 ? sampled.T[k] * sampled.r[k] * sampled.r[k] / config_.lambda0 : sampled.r[k];
  };
  std::size_t top_cell = 0;
  const double depth = config_.weight_zone_depth;
  while (top_cell < sampled.size() &&
         !(sampled.n[top_cell] > 0 && config_.kn0 / sampled.n[top_cell] >= depth * scale_height(top_cell)))
    ++top_cell;
  if (top_cell == sampled.size()) return;  // no such layer below R1: one weight
  const double n_top = sampled.n[top_cell];
  // zone_begin[k]: the lowest sampled cell centre of zone k (k = 1 .. top).
  std::vector<double> zone_begin(static_cast<std::size_t>(top) + 1, INFINITY);
  int zone = 0;
  for (std::size_t k = 0; k < sampled.size(); ++k) {
    int own = top;
    if (k < top_cell && sampled.n[k] > 0)
      own = std::clamp(static_cast<int>(std::floor(std::log2(config_.weight_zones * n_top / sampled.n[k]))), 0, top);
    for (; zone < own; ++zone) zone_begin[static_cast<std::size_t>(zone) + 1] = sampled.r[k];
  }
  const std::uint32_t cells = mesh_.cells();
  for (std::uint32_t c = 1; c < cells; ++c) {
    int k = 0;
    while (k < top && zone_begin[static_cast<std::size_t>(k) + 1] <= mesh_.center(c)) ++k;
    cell_zone_[c] = static_cast<std::uint8_t>(k);
  }
  // Every molecule now in a zone k > 0 becomes 2^k molecules of its zone's weight.
  keys_from_order();
  const auto S = static_cast<std::uint32_t>(config_.subcells);
  for (std::uint32_t c = 1; c < cells; ++c) {
    const int copies = (1 << cell_zone_[c]) - 1;
    for (std::uint32_t i = offsets_[c * S]; i < offsets_[(c + 1) * S]; ++i)
      for (int copy = 0; copy < copies; ++copy) {
        parts_.push_back(parts_.r[i], parts_.vr[i], parts_.vt1[i], parts_.vt2[i]);
        key_.push_back(key_[i]);
      }
  }
  apply_levels();
  monitor_.rescale(weight_ * zone_factor_.back() / source_rate);
  sort();
}

Fate Simulation::cross_level(double& r, double& vr, double& vt, int level, int to, Engine& rng) const {
  const double r1 = mesh_.r1();
  const auto fly = [&](double dt) {
    vt *= mover_.advance(r, vr, vt * vt, dt);
    return r >= 1 && r < r1 ? Fate::stays : apply_boundaries(r, vr, vt, r1, mover_.gm);
  };
  const auto period = [&](int k) { return dt_ * static_cast<double>(1u << k); };
  // Continues a molecule that just entered a cell of level `into` after whole steps of level `from` by a
  // random whole number (0 .. 2^(into - from) - 1) of those steps: its phase is then uniform over the longer one.
  const auto spread_phase = [&](int from, int into) {
    if (into <= from) return Fate::stays;
    const auto extra = static_cast<int>(uniform_open(rng) * static_cast<double>(1 << (into - from)));
    return extra > 0 ? fly(extra * period(from)) : Fate::stays;
  };
  if (to > level) {
    const Fate f = fly(period(level));
    return f != Fate::stays ? f : spread_phase(level, cell_level_[mesh_.locate(r)]);
  }
  // Into a finer level: the step again in steps of that level, stopping at the first to end in a finer cell,
  // whose overshoot past the boundary is then uniform over the finer step.
  for (int k = 0; k < (1 << (level - to)); ++k) {
    const Fate f = fly(period(to));
    if (f != Fate::stays) return f;
    if (cell_level_[mesh_.locate(r)] < level) break;
  }
  return spread_phase(to, cell_level_[mesh_.locate(r)]);
}

void Simulation::sort() {
  // Stable counting sort by (cell, sub-cell) key, computed where molecules moved; dead molecules
  // (key `dead`) drop out. Sub-cells keep collision partners close and the order within a cell
  // nearly radial.
  count_threads();
  order_by_keys();
}

void Simulation::count_threads() {
  partition_threads();
  team_->run("sort count", [&](int t) {
    const auto [begin, end] = thread_range(split_, t, parts_.size());
    count_keys(t, split_, begin, end);
  });
  appended_begin_ = parts_.size();  // none appended: all counted with their threads
  count_keys(config_.threads, split_, appended_begin_, appended_begin_);
}

void Simulation::count_keys(int t, const ThreadSplit& split, std::size_t begin, std::size_t end) {
  const std::uint32_t keys = mesh_.cells() * static_cast<std::uint32_t>(config_.subcells);
  const auto k = static_cast<std::size_t>(t);
  auto& h = hist_[k];
  h.assign(keys + 1, 0);
  for (std::size_t i = begin; i < end; ++i) ++h[std::min(key_[i], keys)];
  // The live keys this thread has molecules in: the prefix reads and writes its counts there only (a thread's
  // molecules lie in its cells and a few beside them; the counts of the others' cells would cross between the
  // cores for nothing).
  // From the molecules where they are few (those appended after the move), else from the counts' ends.
  std::uint32_t lo = keys, hi = 0;
  if ((end - begin) * 8 < keys) {
    for (std::size_t i = begin; i < end; ++i)
      if (key_[i] < keys) {
        lo = std::min(lo, key_[i]);
        hi = std::max(hi, key_[i] + 1);
      }
  } else {
    const auto occupied = [&](std::uint32_t c) { return c != 0; };
    lo = static_cast<std::uint32_t>(std::find_if(h.begin(), h.end() - 1, occupied) - h.begin());
    hi = static_cast<std::uint32_t>(keys - (std::find_if(h.rbegin() + 1, h.rend(), occupied) - (h.rbegin() + 1)));
  }
  count_range_[k] = {lo, std::max(lo, hi)};
  if (!shares_prefix()) return;
  // This thread's molecules in each share of the shared prefix, from its counts in its cache: the prefix then
  // needs no pass over the other threads' counts before it.
  auto& share = share_count_[k];
  share.resize(static_cast<std::size_t>(config_.threads));
  for (std::size_t u = 0; u < share.size(); ++u) {
    const std::uint32_t first = std::clamp(prefix_share_begin(split, u), lo, hi);
    const std::uint32_t last = std::clamp(prefix_share_begin(split, u + 1), lo, hi);
    share[u] = std::accumulate(h.begin() + first, h.begin() + last, 0u);
  }
}

bool Simulation::shares_prefix() const {
  // On many keys the threads share the prefix, each over the keys of its cells; on few, one thread does it alone,
  // before the parallel phase. Measured on 2 threads (KINESCAPE_PHASE_TIMES=1, session 27, each thread's count
  // of every key read): lambda0 = 0, Kn0 = 1e-3, R1 = 5 (2024 keys), by one thread the prefix took 0.47 s of
  // 15.4 (perf; the other thread's counts cross between the cores a cache line at a time), shared the steps'
  // serial part fell 0.70 -> 0.20 s and the scatter rose 2.94 -> 3.10 s; lambda0 = 10, Kn0 = 0.01, R1 = 12
  // (336 keys, 2000 molecules a step), shared the serial part fell 0.78 -> 0.60 s and the scatter rose 1.95 ->
  // 2.65 s.
  constexpr std::uint32_t shared_prefix_keys = 1024;
  return config_.threads > 1 && mesh_.cells() * static_cast<std::uint32_t>(config_.subcells) >= shared_prefix_keys;
}

std::uint32_t Simulation::prefix_share_begin(const ThreadSplit& split, std::size_t u) const {
  return split.cell[u] * static_cast<std::uint32_t>(config_.subcells);
}

void Simulation::order_by_keys() {
  const bool shared = begin_sort();
  const std::uint32_t keys = mesh_.cells() * static_cast<std::uint32_t>(config_.subcells);
  team_->run("sort", [&](int t) {
    if (shared) share_prefix(t);
    scatter(t, 0, keys, true);
  });
  end_sort();
}

bool Simulation::begin_sort() {
  const std::uint32_t keys = mesh_.cells() * static_cast<std::uint32_t>(config_.subcells);
  const std::size_t n = parts_.size();
  const bool shared = shares_prefix();
  scatter_split_.cell = split_.cell;
  scatter_split_.begin = split_.begin;
  std::swap(parts_, scratch_);
  std::swap(key_, sort_keys_);
  std::swap(offsets_, previous_offsets_);  // the split of a shared prefix is computed from them during it
  offsets_.resize(keys + 1);
  parts_.resize(n);  // at least the live ones
  key_.resize(n);
  if (!shared) prefix_keys(0, keys + 1, 0);
  return shared;
}

void Simulation::prefix_keys(std::uint32_t first, std::uint32_t last, std::uint32_t running) {
  // In pieces of keys where the same counts have molecules (between the ends of their ranges): most keys lie in
  // one count's range only, where the prefix is a plain scan (session 29, lambda0 = 0, Kn0 = 1e-3, R1 = 5 on 1
  // thread, against a test of every count's range at every key: 13.35 -> 13.11 ns per particle-step).
  constexpr std::size_t max_counts = RunConfig::max_threads + 1;  // the threads' and the appended molecules'
  std::uint32_t ends[2 * max_counts + 2];
  std::size_t n_ends = 0;
  ends[n_ends++] = first;
  ends[n_ends++] = last;
  for (const auto& [lo, hi] : count_range_)
    for (const std::uint32_t e : {lo, hi})
      if (e > first && e < last) ends[n_ends++] = e;
  std::sort(ends, ends + n_ends);
  std::uint32_t* offsets = offsets_.data();
  for (std::size_t p = 0; p + 1 < n_ends; ++p) {
    const std::uint32_t a = ends[p], b = ends[p + 1];
    std::uint32_t* counts[max_counts];  // of the counts whose range holds [a, b), in thread order
    std::size_t n = 0;
    for (std::size_t u = 0; u < hist_.size(); ++u)
      if (count_range_[u].first <= a && b <= count_range_[u].second) counts[n++] = hist_[u].data();
    if (n == 1) {
      std::uint32_t* h = counts[0];
      for (std::uint32_t key = a; key < b; ++key) {
        offsets[key] = running;
        const std::uint32_t c = h[key];
        h[key] = running;
        running += c;
      }
      continue;
    }
    for (std::uint32_t key = a; key < b; ++key) {
      offsets[key] = running;
      for (std::size_t u = 0; u < n; ++u) {
        const std::uint32_t c = counts[u][key];
        counts[u][key] = running;
        running += c;
      }
    }
  }
}

void Simulation::share_prefix(int t) {
  const auto k = static_cast<std::size_t>(t);
  std::uint32_t running = 0;  // the molecules in the shares before this thread's
  for (const auto& share : share_count_) running = std::accumulate(share.begin(), share.begin() + t, running);
  // The keys of its cells (the last thread's also the dead ones' slot, whose offset is the live count).
  const bool last_share = t + 1 == config_.threads;
  prefix_keys(prefix_share_begin(scatter_split_, k), prefix_share_begin(scatter_split_, k + 1) + (last_share ? 1 : 0),
              running);
  team_->barrier(t);
}

void Simulation::scatter(int t, std::uint32_t lo, std::uint32_t hi, bool inside) {
  // Each thread scatters the molecules it counted (its range of the order before this sort, in its cache: equal
  // shares of the molecules scattered by either thread were measured 3% slower in all, with the move's split
  // balanced by collision work; session 26, equal shares counted in pieces by the move: the scatter 3.1 -> 2.85 s,
  // the collisions after it +0.17 s, of 16 s at lambda0 = 0, Kn0 = 1e-3); the last thread also those appended
  // since the move, with their own counts.
  const auto [begin, end] = thread_range(scatter_split_, t, scratch_.size());
  const bool last = t + 1 == config_.threads;
  const std::size_t moved = last ? appended_begin_ : end;
  scatter_range(hist_[static_cast<std::size_t>(t)].data(), begin, moved, lo, hi, inside);
  if (last) scatter_range(hist_.back().data(), moved, end, lo, hi, inside);
}

void Simulation::scatter_range(std::uint32_t* slot, std::size_t begin, std::size_t end, std::uint32_t lo,
                               std::uint32_t hi, bool inside) {
  const std::uint32_t keys = mesh_.cells() * static_cast<std::uint32_t>(config_.subcells);
  const std::uint32_t width = hi - lo;  // a key in [lo, hi): key - lo < width, unsigned (dead keys >= keys >= hi)
  // The arrays' addresses held in locals: the compiler cannot tell that the stores leave the vectors unchanged.
  const std::uint32_t* key = sort_keys_.data();
  const double *r = scratch_.r.data(), *vr = scratch_.vr.data(), *vt1 = scratch_.vt1.data(), *vt2 = scratch_.vt2.data();
  double *to_r = parts_.r.data(), *to_vr = parts_.vr.data(), *to_vt1 = parts_.vt1.data(), *to_vt2 = parts_.vt2.data();
  const auto place = [&](std::size_t i) {
    const std::uint32_t j = slot[key[i]]++;
    to_r[j] = r[i];
    to_vr[j] = vr[i];
    to_vt1[j] = vt1[i];
    to_vt2[j] = vt2[i];
  };
  if (inside) {
    for (std::size_t i = begin; i < end; ++i)
      if (key[i] - lo < width) place(i);
    return;
  }
  // The molecules bound for other threads' cells are few, those that crossed a boundary of the split: a block of
  // keys without one is passed over by a test the compiler vectorizes (a scalar test of every key cost 1 s of
  // 15 per thread at lambda0 = 0, Kn0 = 1e-3, R1 = 5).
  const auto leaves = [&](std::uint32_t key) {  // no branch: the block's loop vectorizes
    return static_cast<std::uint32_t>(key < keys) & static_cast<std::uint32_t>(key - lo >= width);
  };
  constexpr std::size_t block = 64;
  for (std::size_t b = begin; b < end; b += block) {
    const std::size_t e = std::min(b + block, end);
    std::uint32_t any = 0;
    for (std::size_t i = b; i < e; ++i) any |= leaves(key[i]);
    if (any == 0) continue;
    for (std::size_t i = b; i < e; ++i)
      if (leaves(key[i])) place(i);
  }
}

void Simulation::end_sort() {
  const std::size_t live = offsets_.back();
  parts_.resize(live);
  key_.resize(live);
}

bool Simulation::split_threads(ThreadSplit& split, const std::vector<std::uint32_t>& offsets) const {
  // One contiguous range of cells per thread, the same in every phase: a thread moves, sorts and collides the
  // molecules it worked in the phase before, still in its core's cache. (Measured at lambda0 = 0, Kn0 = 1e-3: a
  // collide split of its own, balanced by collision work, made the next move 20-40% slower, and 16 interleaved
  // blocks per thread, which balanced every phase, made the move 30% slower.) The ranges are of about equal work:
  // a molecule's move (move_cost(): more where the orbit needs sub-steps, as in free molecular flow near R0), count
  // and scatter, and collision_cost per NTC candidate pair the cell draws at its running
  // majorant (read here, before the collisions of the phase it is for, though they raise it: the split must be
  // the same for a step's collisions and the next move, which may run in one phase). The dense cells near R0 hold
  // most candidates, and there the majorant rises most above its initial value.
  // Without a sorted order for the current mesh (before the first sort, after a new mesh) the ranges are equal
  // in indices.
  const auto T = static_cast<std::size_t>(config_.threads);
  const auto S = static_cast<std::uint32_t>(config_.subcells);
  const std::uint32_t cells = mesh_.cells();
  const bool sorted = offsets.size() == cells * S + 1 && offsets.back() <= parts_.size();
  const std::size_t total = sorted ? offsets.back() : parts_.size();
  split.cell.assign(T + 1, cells);
  split.begin.assign(T + 1, total);
  split.cell[0] = 0;
  split.begin[0] = 0;
  if (!sorted || T == 1) {
    for (std::size_t t = 1; t < T; ++t) split.begin[t] = total * t / T;
    return sorted;
  }
  // Measured on 2 threads (wall ns per particle-step; KINESCAPE_PHASE_TIMES=1 for each thread's busy time): at the
  // initial majorant with 3 (session 25), 25.1-25.4 at lambda0 = 10, Kn0 = 0.01 (R1 = 12, the thread with the
  // dense cells busy 12.0 s against 8.3 s) and 8.2-8.3 at lambda0 = 0, Kn0 = 1e-3, R1 = 5; at the running
  // majorant with 4, 22.5 (5.8 against 5.4 s) and 8.3; with 3 or 6, 23.1-24.2 and 8.2-8.4.
  constexpr double collision_cost = 4;
  auto& cost = split.cost;
  cost.resize(cells + 1);
  cost[0] = 0;
  for (std::uint32_t c = 0; c < cells; ++c) {
    const double count = offsets[(c + 1) * S] - offsets[c * S];
    const double majorant = config_.collisions ? ntc_[c].sigma_g_max : 0.0;
    const double candidates = count * count * majorant * cell_pair_factor_[c];
    cost[c + 1] = cost[c] + count * cell_move_cost_[c] + collision_cost * candidates;
  }
  std::uint32_t c = 0;
  for (std::size_t t = 1; t < T; ++t) {
    const double target = cost[cells] * static_cast<double>(t) / static_cast<double>(T);
    while (c < cells && cost[c] < target) ++c;
    split.cell[t] = c;
    split.begin[t] = offsets[c * S];
  }
  return sorted;
}

double Simulation::move_cost(std::uint32_t c) const {
  if (mover_.gm == 0) return 1;  // straight flight
  const double h = cell_dt(c) / mover_.accuracy;
  const double steps2 = KeplerMover::step_rate2(mover_.gm, mesh_.center(c), 1.5) * h * h;
  // Each sub-step beyond the first at 0.9 of a whole molecule's step: measured on 2 threads in free molecular flow
  // (`--lambda0 2 --kn0 1 --r1 4 --collisions off --particles-per-cell 2000`, KINESCAPE_PHASE_TIMES=1: the
  // threads' busy time 3.62 / 1.10 s split by molecules; 2.20 / 1.93 at 0.9; 2.24 / 1.86 at 0.7 and 0.8; 2.06 /
  // 2.77 at 1, a cell further: the few wide cells there make the split coarse).
  constexpr double substep_cost = 0.9;
  return steps2 > 1 ? 1 + substep_cost * (std::sqrt(steps2) - 1) : 1.0;
}

void Simulation::set_ranges_in_order(ThreadSplit& split) const {
  const auto S = static_cast<std::uint32_t>(config_.subcells);
  split.begin.resize(split.cell.size());
  for (std::size_t u = 0; u < split.cell.size(); ++u) split.begin[u] = offsets_[split.cell[u] * S];
}

std::pair<std::size_t, std::size_t> Simulation::thread_range(const ThreadSplit& split, int t, std::size_t n) {
  const auto k = static_cast<std::size_t>(t);
  return {split.begin[k], k + 1 == split.begin.size() - 1 ? n : split.begin[k + 1]};
}

void Simulation::sort_collide_and_sample() {
  const int T = config_.threads;
  const auto S = static_cast<std::uint32_t>(config_.subcells);
  const std::uint32_t keys = mesh_.cells() * S;
  const auto cell_begin = [&](std::uint32_t c) { return offsets_[c * S]; };
  // The sort and the collisions in one phase: a thread first scatters the molecules bound for the other threads'
  // cells, meets them at a barrier, then scatters its own and collides its cells at once, so that neither the
  // sort's imbalance nor the collisions' waits for the slower thread alone (measured in session 27 on 2 threads at
  // lambda0 = 0, Kn0 = 1e-3, R1 = 5 as separate phases: the slower thread's scatter plus the slower thread's
  // collisions 13.99 s busy, either thread's own sum 13.63 and 13.33 s). The split of the collisions (and the
  // next move) follows the sorted counts: this sort's, before the phase, where one thread does the prefix; where
  // the threads share it, the sort's before, by the first thread before its part of the prefix (the others read
  // the split after the prefix's barrier). A split from this sort's counts, computed by every thread after the
  // shared prefix, had each thread read every cell's offset, so that the prefix's writes waited for their lines to
  // come back from the other core (session 29, lambda0 = 0, Kn0 = 1e-3, R1 = 5 on 2 threads: the prefix of the
  // thread with the dense cells 0.49 s of 14.8, ~9 ns a key; 7.75 -> 7.35 ns per particle-step). The molecules'
  // ranges in the sorted order then follow from the offsets after the prefix (set_ranges_in_order()).
  const bool shared = begin_sort();
  if (shared)
    split_in_order_.resize(static_cast<std::size_t>(T));
  else
    partition_threads();
  // The next step's move, by each thread right after its collisions (its molecules, in its cache, and its stream
  // next in the same order), when nothing happens between the two steps: one hand-off between threads less, and
  // a thread with few collisions starts moving instead of waiting for the other's dense cells. Same bytes.
  const bool move_ahead = next_step_is_plain();
  std::vector<double> coll(T, 0);
  team_->run("sort and collide (and the next move)", [&](int t) {
    const auto k = static_cast<std::size_t>(t);
    if (shared) {
      if (t == 0) split_threads(split_, previous_offsets_);
      share_prefix(t);
    }
    const std::uint32_t first_cell = split_.cell[k], end_cell = split_.cell[k + 1];
    if (T > 1) {
      scatter(t, first_cell * S, end_cell * S, false);
      team_->barrier(t);
    }
    scatter(t, first_cell * S, end_cell * S, true);
    Engine& rng = streams_[t];
    double my_coll = 0;
    for (std::uint32_t c = first_cell; c < end_cell; ++c) {
      const std::uint32_t begin = cell_begin(c), end = offsets_[(c + 1) * S];
      if (config_.collisions) {
        // A weight zone's copies of one molecule sit at one radius: a sub-cell holding them would give its
        // neighbours too many of their collisions and them too few (the rate is the whole cell's), so partners
        // there are drawn from the whole cell, which Bird's NTC counts exactly; copies drawn together have
        // g = 0 and never collide, as one molecule would not with itself. The cell is already <= l / 3.
        const std::uint32_t whole[2] = {begin, end};
        const bool lighter = cell_zone_[c] > 0;
        const CollisionCell cell{begin, end, lighter ? whole : &offsets_[c * S], lighter ? 1u : S, mesh_.lo(c),
                                 mesh_.hi(c), mesh_.volume(c)};
        const bool sampling = phase_ == Phase::sampling;
        const auto n = static_cast<double>(collide_cell(collide_, parts_, cell, cell_dt(c) * cell_weight_[c], ntc_[c],
                                                        rng, sampling ? &sep_sum_[c] : nullptr));
        my_coll += n;
        if (sampling) sep_count_[c] += n;
      }
      window_.add_cell(c, parts_, begin, end);
    }
    // Each histogram is one cell's, so one thread's: filled before that thread moves on.
    for (std::size_t h = 0; h < histograms_.size() && phase_ == Phase::sampling; ++h) {
      const std::uint32_t c = histogram_cells_[h];
      if (c < first_cell || c >= end_cell) continue;
      auto& hist = histograms_[h];
      const double inv = 1 / hist.bin_width();
      for (std::uint32_t i = cell_begin(c); i < offsets_[(c + 1) * S]; ++i) {
        const double b = (parts_.vr[i] - hist.v_min) * inv;
        if (b >= 0 && b < static_cast<double>(hist.counts.size())) hist.counts[static_cast<std::size_t>(b)] += 1;
      }
    }
    coll[t] = my_coll;
    if (move_ahead && shared) {
      split_in_order_[k].cell = split_.cell;
      set_ranges_in_order(split_in_order_[k]);
    }
    if (move_ahead) move_molecules(t, shared ? split_in_order_[k] : split_, offsets_[keys]);
  });
  if (shared) set_ranges_in_order(split_);
  end_sort();
  for (int t = 0; t < T; ++t) collisions_ += coll[t];
  window_.steps += 1;
  moved_ahead_ = move_ahead;
}

double Simulation::window_length() const {
  return phase_ == Phase::transient ? config_.batch_time / static_cast<double>(subwindows_per_window) : config_.batch_time;
}

bool Simulation::next_step_is_plain() const {
  // After this step, advance_transient() / advance_sampling() end a window only once window_time_ (then
  // window_time_ + dt_, the same sum) reaches its length; probes are traced between the collisions and the move.
  return phase_ != Phase::done && !probing() && window_time_ + dt_ < window_length();
}

void Simulation::step() {
  const double start = team_->timed() ? ThreadTeam::now() : 0;
  // The move counts the keys of its threads' ranges for the sort, whose ranges are the same (a function of the
  // sorted order) but when the order is not yet sorted for this mesh: they then follow the molecule count, which
  // the injection changes, and the sort counts again.
  bool counted = true;  // a move run ahead followed the sort of the step before
  if (!moved_ahead_) {
    counted = partition_threads();
    team_->run("move", [&](int t) { move_molecules(t, split_, parts_.size()); });
  }
  const std::size_t moved = move_tally_.front().molecules;
  finish_move();
  inject();
  if (counted) {
    // Their own count (the last thread scatters them, after its own): the injected ones lie in the first cell,
    // and in the last thread's count they would make the first thread's part of the shared prefix touch all of
    // that count's keys below its cells (a cache line to and fro between the cores for every 16 keys).
    appended_begin_ = moved;
    count_keys(config_.threads, split_, moved, parts_.size());
  } else {
    count_threads();
  }
  sort_collide_and_sample();
  if (probing()) trace_probes();
  time_ += dt_;
  window_time_ += dt_;
  if (team_->timed()) step_seconds_ += ThreadTeam::now() - start;
}

void Simulation::trace_probes() {
  const GasSnapshot gas{parts_, offsets_, mesh_, cell_weight_, ntc_, static_cast<std::uint32_t>(config_.subcells),
                        dt_, cell_level_};
  // The deal of the crossings begins with a thread that follows the run's history (the launches so far, which
  // the checkpoint keeps), so that no thread always gets the odd one.
  const auto first_thread = static_cast<std::size_t>(probe_tally_.launches) % static_cast<std::size_t>(config_.threads);
  const ProbeTally step = probes_.trace(gas, collide_, mover_, *team_, first_thread);
  window_probe_score_ += step.score;
  window_probe_energy_ += step.energy;
  probe_tally_.add(step);
}

void Simulation::reset_window() {
  window_.reset(mesh_.cells());
  window_escaped_ = 0;
  window_energy_ = 0;
  window_probe_score_ = 0;
  window_probe_energy_ = 0;
  window_time_ = 0;
}

void Simulation::finish_batch() {
  const double phi_unit = weight_ / (source_rate * window_time_);
  const bool probes = probes_.on();
  phi_batches_.values.push_back((probes ? window_probe_score_ : window_escaped_) * phi_unit);
  energy_batches_.values.push_back((probes ? window_probe_energy_ : window_energy_) * phi_unit);
  if (probes) direct_batches_.values.push_back(window_escaped_ * phi_unit);
  batch_end_times_.push_back(time_);
  const Profile batch = make_profile(mesh_, window_, cell_weight_);
  for (std::size_t c = 0; c < batch.size(); ++c) {
    n_batch_sum_[c] += batch.n[c];
    n_batch_sq_[c] += batch.n[c] * batch.n[c];
    flux_batch_sum_[c] += batch.flux[c];
    flux_batch_sq_[c] += batch.flux[c] * batch.flux[c];
  }
  sampling_.merge(window_);
  reset_window();
}

namespace {

/// The radial group of radius r among `groups` equally spaced in log r over [R0, r1].
int radial_group(double r, double r1, int groups) {
  return std::clamp(static_cast<int>(std::log(r) / std::log(r1) * groups), 0, groups - 1);
}

/// Mean 4 pi r^2 n u in `groups` radial groups equally spaced in log r (molecule-weighted; NaN if empty).
std::vector<double> group_fluxes(const Profile& p, double r1, int groups) {
  std::vector<double> sum(groups, 0), w(groups, 0);
  for (std::size_t c = 0; c < p.size(); ++c) {
    if (p.molecules[c] <= 0) continue;
    const int g = radial_group(p.r[c], r1, groups);
    sum[g] += p.flux[c] * p.molecules[c];
    w[g] += p.molecules[c];
  }
  std::vector<double> out(groups);
  for (int g = 0; g < groups; ++g) out[g] = w[g] > 0 ? sum[g] / w[g] : NAN;  // NaN: no gas in the group
  return out;
}

/// Local Knudsen number l / r of the same radial groups at their volume-averaged density (infinite for an
/// empty group or without collisions).
std::vector<double> group_knudsen(const Profile& p, const ShellMesh& mesh, double r1, double kn0, int groups) {
  std::vector<double> real(groups, 0), volume(groups, 0), radius(groups, 0);
  for (std::size_t c = 0; c < p.size(); ++c) {
    const int g = radial_group(p.r[c], r1, groups);
    const double v = mesh.volume(static_cast<std::uint32_t>(c));
    volume[g] += v;
    radius[g] += v * p.r[c];
    if (p.molecules[c] > 0) real[g] += p.n[c] * v;
  }
  std::vector<double> knudsen(groups, INFINITY);
  for (int g = 0; g < groups; ++g)
    if (real[g] > 0) knudsen[g] = kn0 / (real[g] / volume[g]) / (radius[g] / volume[g]);
  return knudsen;
}

/// Density interpolated (log-linear) between cell centres of a sampled profile.
std::function<double(double)> sampled_density(const Profile& p) {
  std::vector<double> r, logn;
  for (std::size_t c = 0; c < p.size(); ++c)
    if (p.n[c] > 0) {
      r.push_back(p.r[c]);
      logn.push_back(std::log(p.n[c]));
    }
  return [r, logn](double x) {
    if (r.empty()) return 1.0;
    if (x <= r.front()) return std::exp(logn.front());
    if (x >= r.back()) return std::exp(logn.back());
    const auto k = static_cast<std::size_t>(std::upper_bound(r.begin(), r.end(), x) - r.begin());
    const double f = (x - r[k - 1]) / (r[k] - r[k - 1]);
    return std::exp(logn[k - 1] + f * (logn[k] - logn[k - 1]));
  };
}

}  // namespace

// Counted by position, not by cell, whose centres move when the mesh is re-adapted: the long-baseline history
// spans that change.
std::vector<double> Simulation::group_contents() const {
  std::vector<double> count(flux_groups, 0);
  const auto S = static_cast<std::uint32_t>(config_.subcells);
  for (std::uint32_t c = 0; c < mesh_.cells(); ++c)
    for (std::uint32_t i = offsets_[c * S]; i < offsets_[(c + 1) * S]; ++i)
      count[radial_group(parts_.r[i], config_.r1, flux_groups)] += zone_factor_[c];
  return count;
}

void Simulation::end_transient() {
  transient_steady_ = verdict_.steady && remeshed_ && warmup_split_ == 1 && fine_gas_settled();
  transient_time_ = time_;
  phase_ = Phase::sampling;
  const std::uint32_t cells = mesh_.cells();
  sampling_.reset(cells);
  n_batch_sum_.assign(cells, 0);
  n_batch_sq_.assign(cells, 0);
  flux_batch_sum_.assign(cells, 0);
  flux_batch_sq_.assign(cells, 0);
  phi_batches_.clear();
  energy_batches_.clear();
  direct_batches_.clear();
  batch_end_times_.clear();
  // The launch radius from the window that proved the gas steady, once (a restarted sampling keeps it).
  if (config_.escape_probes > 0 && probes_.radius() == 0)
    probes_.place(make_profile(mesh_, last_window_, cell_weight_), mesh_, config_.lambda0, config_.kn0,
                  config_.probe_depth);
  reset_window();
  if (!transient_steady_) phase_ = Phase::done;
}

bool Simulation::fine_gas_settled() const {
  return config_.warmup_split == 1 || time_ - warmup_time_ >= config_.min_fine_time;
}

void Simulation::split_warmup() {
  // Every warm-up molecule becomes warmup_split_ molecules of 1/warmup_split_ the weight. The copies
  // share a position and velocity until their first collisions (or their exit, in the exosphere); the
  // full-resolution gas must then prove steady again, watched afresh (SteadyStateMonitor::split).
  const auto k = static_cast<std::size_t>(warmup_split_);
  const std::size_t n = parts_.size();
  keys_from_order();
  parts_.resize(n * k);
  key_.resize(n * k);
  for (std::size_t copy = 1; copy < k; ++copy) {
    std::copy_n(parts_.r.begin(), n, parts_.r.begin() + static_cast<std::ptrdiff_t>(copy * n));
    std::copy_n(parts_.vr.begin(), n, parts_.vr.begin() + static_cast<std::ptrdiff_t>(copy * n));
    std::copy_n(parts_.vt1.begin(), n, parts_.vt1.begin() + static_cast<std::ptrdiff_t>(copy * n));
    std::copy_n(parts_.vt2.begin(), n, parts_.vt2.begin() + static_cast<std::ptrdiff_t>(copy * n));
    std::copy_n(key_.begin(), n, key_.begin() + static_cast<std::ptrdiff_t>(copy * n));
  }
  weight_ /= static_cast<double>(warmup_split_);
  apply_levels();
  inject_carry_ *= static_cast<double>(warmup_split_);
  warmup_time_ = time_;
  warmup_split_ = 1;
  monitor_.split(static_cast<double>(k));
  last_window_.reset(mesh_.cells());
  sort();
}

bool Simulation::advance_transient() {
  step();
  if (window_time_ < window_length()) return false;
  const Profile sub = make_profile(mesh_, window_, cell_weight_);
  // The monitor counts escapes at the weight of the exit cell (all of them, but for one crossing several zones
  // in a step), for their Poisson error.
  monitor_.add({window_time_, window_escaped_ / zone_factor_.back(), group_fluxes(sub, config_.r1, flux_groups),
                group_contents(),
                group_knudsen(sub, mesh_, config_.r1, config_.collisions ? config_.kn0 : INFINITY, flux_groups)});
  last_window_.merge(window_);
  reset_window();
  if (!monitor_.window_complete()) return true;
  verdict_ = monitor_.verdict();
  const bool steady = time_ >= config_.min_transient && verdict_.steady;
  if (steady && remeshed_ && warmup_split_ > 1) {
    split_warmup();
    return true;
  }
  if (steady && remeshed_ && fine_gas_settled()) {
    end_transient();
    return true;
  }
  if (steady && !remeshed_) {
    // One re-adaptation of the mesh (and step) to the sampled density, then prove steadiness again.
    const Profile sampled = make_profile(mesh_, last_window_, cell_weight_);
    MeshRules rules;
    rules.lambda0 = config_.lambda0;
    rules.kn0 = config_.kn0;
    rules.r1 = config_.r1;
    rules.mfp_fraction = config_.cell_factor;
    adopt_mesh(ShellMesh::build(rules, sampled_density(sampled), [](double) { return 1.0; }));
    choose_time_step(&sampled);
    place_weight_zones(sampled);
    monitor_.restart_windows();
    remeshed_ = true;
  }
  last_window_.reset(mesh_.cells());
  if (time_ > config_.max_transient) end_transient();
  return true;
}

bool Simulation::advance_sampling() {
  step();
  if (window_time_ < window_length()) return false;
  finish_batch();
  const auto nb = static_cast<int>(phi_batches_.values.size());
  const double phi = phi_batches_.mean(), err = phi_batches_.standard_error();
  const bool converged = nb >= config_.min_batches && phi > 0 && err <= config_.target_error * phi;
  if (!converged && nb < config_.max_batches) return true;
  // The escape rate must also be stationary across the sampling: its two halves agree within 2 sigma (a
  // restart only costs time, so the test is strict: 5% of stationary runs sample twice).
  // A bound atmosphere can pass the transient's tests while still relaxing where its statistics are thin
  // (measured: lambda0 = 12, Kn0 = 3e-3, R1 = 6 sampled Phi/Phi00 = 0.79(16)e-4 over its first third and
  // 1.6(2)e-4 over the rest). Then the sampling so far is treated as transient and starts again.
  const auto [drift, drift_err] = phi_batches_.half_difference();
  batches_stationary_ = std::abs(drift) <= 2 * drift_err;
  if (!batches_stationary_ && converged && sampling_restarts_ < max_sampling_restarts) {
    ++sampling_restarts_;
    end_transient();
    return true;
  }
  phase_ = Phase::done;
  return true;
}

ProgressInfo Simulation::progress_info() const {
  if (phase_ == Phase::transient) return {phase_, time_, verdict_.phi, 0, -1, parts_.size(), escaped_};
  const auto nb = static_cast<int>(phi_batches_.values.size());
  const double phi = phi_batches_.mean(), err = phi_batches_.standard_error();
  // Before min_batches the batches done; then the error's way to the target (it falls as 1/sqrt(batches)),
  // unknown while no escape has been scored (a rare escape: Phi = 0 for hundreds of R0/C0 at lambda0 = 20).
  double fraction = -1;
  if (nb < config_.min_batches)
    fraction = static_cast<double>(nb) / config_.min_batches;
  else if (phi > 0 && std::isfinite(err))
    fraction = std::min(1.0, std::pow(config_.target_error * phi / err, 2));
  return {phase_, time_, phi, nb >= 2 ? err : 0.0, fraction, parts_.size(), escaped_};
}

RunSummary Simulation::run(const RunHooks& hooks) {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  const auto wall = [&] { return wall_before_ + std::chrono::duration<double>(clock::now() - start).count(); };
  interrupted_ = false;
  while (phase_ != Phase::done) {
    const bool boundary = phase_ == Phase::transient ? advance_transient() : advance_sampling();
    if (!boundary) continue;
    if (hooks.progress) hooks.progress(progress_info());
    if (config_.max_time > 0 && wall() > config_.max_time) {
      if (phase_ == Phase::transient) end_transient();
      phase_ = Phase::done;
      out_of_time_ = true;
    }
    if (phase_ != Phase::done && hooks.interrupt && hooks.interrupt()) {
      wall_before_ = wall();
      interrupted_ = true;
      return {};
    }
  }
  wall_before_ = wall();
  return summary();
}

RunSummary Simulation::summary() {
  RunSummary s;
  s.time_transient = transient_time_;
  s.time_warmup = warmup_time_;
  s.steady = transient_steady_ && batches_stationary_;
  std::tie(s.batch_drift, s.batch_drift_err) = phi_batches_.half_difference();
  s.sampling_restarts = sampling_restarts_;
  char drift[160];
  std::snprintf(drift, sizeof drift, "; across the sampling the second half of the batches differs from the first by %.3g +- %.2g",
                s.batch_drift, s.batch_drift_err);
  const std::string restarts =
      sampling_restarts_ > 0 ? " (sampling restarted " + std::to_string(sampling_restarts_) + " times)" : "";
  s.steady_reason = (s.steady ? "steady: " : "NOT steady: ") + verdict_.describe() + drift + restarts +
                    (out_of_time_ ? " (stopped by --max-time)" : "");
  s.flux_max_deviation = verdict_.max_flux_deviation;
  s.time_sampling = time_ - transient_time_;
  const std::uint32_t cells = mesh_.cells();
  profile_ = make_profile(mesh_, sampling_, cell_weight_);
  const double nb = static_cast<double>(phi_batches_.values.size());
  flux_err_.assign(cells, 0);
  n_err_.assign(cells, 0);
  for (std::uint32_t c = 0; c < cells && nb >= 2; ++c) {
    const auto sem = [nb](double sum, double sq) {
      const double m = sum / nb;
      return std::sqrt(std::max(0.0, sq / nb - m * m) / (nb - 1));
    };
    flux_err_[c] = sem(flux_batch_sum_[c], flux_batch_sq_[c]);
    n_err_[c] = sem(n_batch_sum_[c], n_batch_sq_[c]);
  }
  s.phi = phi_batches_.mean();
  s.phi_err = phi_batches_.standard_error();
  if (probes_.on()) {
    s.estimator = "probes";
    s.phi_direct = direct_batches_.mean();
    s.phi_direct_err = direct_batches_.standard_error();
    BatchSeries difference;
    for (std::size_t b = 0; b < phi_batches_.values.size(); ++b)
      difference.values.push_back(phi_batches_.values[b] - direct_batches_.values[b]);
    s.probe_difference = difference.mean();
    s.probe_difference_err = difference.standard_error();
  } else if (config_.escape_probes > 0) {
    s.probe_note = transient_steady_ ? "no cell below R1 has l >= probe-depth H: escape probes off"
                                     : "not steady: no sampling, no probes";
  }
  s.probe_radius = probes_.radius();
  s.probes = probe_tally_;
  s.energy_escape = energy_batches_.mean();
  s.energy_escape_err = energy_batches_.standard_error();
  s.batches = nb;
  s.batch_autocorrelation = phi_batches_.lag1_autocorrelation();
  s.n_emitted = emitted_;
  s.n_escaped = escaped_;
  s.n_absorbed = absorbed_;
  s.particle_steps = particle_steps_;
  s.collisions = collisions_;
  s.dt = dt_;
  const int top = cell_level_.empty() ? 0 : *std::max_element(cell_level_.begin(), cell_level_.end());
  s.dt_max = dt_ * static_cast<double>(1u << top);
  s.step_levels_used = top + 1;
  s.weight_zones_used = 1 << cell_zone_.back();
  const auto lightest = std::find(cell_zone_.begin(), cell_zone_.end(), cell_zone_.back());
  s.weight_zone_radius = cell_zone_.back() > 0 ? mesh_.lo(static_cast<std::uint32_t>(lightest - cell_zone_.begin())) : 0.0;
  s.dt_collision_time = dt_collision_time_;
  s.weight = weight_;
  s.cells = cells;
  s.molecules_final = parts_.size();
  for (std::uint32_t c = 0; c < cells; ++c)
    if (sep_count_[c] > 0 && profile_.n[c] > 0)
      s.max_separation_over_mfp =
          std::max(s.max_separation_over_mfp, sep_sum_[c] / sep_count_[c] / (config_.kn0 / profile_.n[c]));
  s.wall_seconds = wall_before_;
  return s;
}

}  // namespace kinescape::dsmc
