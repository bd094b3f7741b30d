#include "kinescape/dsmc/escape_probes.hpp"

#include "kinescape/dsmc/boundary.hpp"

#include <boost/random/binomial_distribution.hpp>

#include <algorithm>
#include <cmath>

namespace kinescape::dsmc {

namespace {

/// How many of n copies pass a trial of probability p (a Bernoulli draw for one copy).
std::uint64_t passing(std::uint64_t n, double p, Engine& rng) {
  if (n == 1) return uniform_open(rng) < p ? 1 : 0;
  using Binomial = boost::random::binomial_distribution<std::int64_t>;
  return static_cast<std::uint64_t>(Binomial(static_cast<std::int64_t>(n), std::min(p, 1.0))(rng));
}

}  // namespace

void ProbeTally::add(const ProbeTally& o) {
  score += o.score;
  energy += o.energy;
  launches += o.launches;
  escapes += o.escapes;
  steps += o.steps;
  splits += o.splits;
  split_cut += o.split_cut;
  most_splits = std::max(most_splits, o.most_splits);
  aged += o.aged;
  clamped += o.clamped;
  stretched += o.stretched;
  score2 += o.score2;
}

EscapeProbes::EscapeProbes(int per_molecule, double energy_split, bool collisions, int threads, std::uint64_t seed)
    : probe_weight_(per_molecule > 0 ? 1.0 / per_molecule : 0.0),
      energy_split_(energy_split),
      collisions_(collisions),
      launches_(static_cast<std::size_t>(threads)),
      stacks_(static_cast<std::size_t>(threads)) {
  // Streams of their own (ids above any gas stream's), so probes never change the gas's random history.
  for (int t = 0; t < threads; ++t) streams_.push_back(make_stream(seed, 1000 + static_cast<std::uint64_t>(t)));
}

void EscapeProbes::place(const Profile& profile, const ShellMesh& mesh, double lambda0, double kn0, double depth) {
  const std::uint32_t cells = mesh.cells();
  // l / H in cell c (infinite in an empty cell).
  const auto knudsen = [&](std::uint32_t c) {
    const double n = profile.n[c], T = profile.T[c], r = mesh.center(c);
    const double scale_height = lambda0 > 0 && T > 0 ? T * r * r / lambda0 : r;
    return n > 0 ? kn0 / n / scale_height : INFINITY;
  };
  std::uint32_t launch = 0;
  while (launch < cells && knudsen(launch) < depth) ++launch;
  radius_ = launch < cells ? mesh.lo(std::max<std::uint32_t>(launch, 1)) : 0.0;
  if (radius_ == 0) return;
  launch = mesh.locate(radius_);
  // The weight window: 1/per_molecule at the exobase (the first cell from the launch cell on with l >= H, else the last
  // cell) and above, n / n_exo times that below it, never rising outward.
  std::uint32_t exobase = launch;
  while (exobase + 1 < cells && knudsen(exobase) < 1) ++exobase;
  const double n_exo = profile.n[exobase] > 0 ? profile.n[exobase] : INFINITY;
  theta2_ = profile.T[exobase] > 0 ? profile.T[exobase] : 1.0;
  target_.assign(cells, INFINITY);
  double target = INFINITY;
  for (std::uint32_t c = launch; c < cells; ++c) {
    if (profile.n[c] > 0) target = std::min(target, probe_weight_ * std::max(profile.n[c] / n_exo, 1.0));
    target_[c] = std::isfinite(target) ? target : probe_weight_;
  }
}

ProbeTally EscapeProbes::trace(const GasSnapshot& gas, const CollideVss& model, const KeplerMover& mover,
                               ThreadTeam& team, std::size_t first_thread) {
  // The crossings in thread order, dealt out in turn from first_thread: they all happen in the thread that moves
  // the molecules near r_b (threads move contiguous ranges of the radially sorted molecules), so each thread
  // tracing its own would leave the others idle; a step has a few (lambda0 = 10, Kn0 = 0.01: 3), so a deal that
  // always began with the first thread gave it the odd one (busy 16.3 s against 10.8 s on 2 threads).
  crossings_.clear();
  for (auto& list : launches_) {
    crossings_.insert(crossings_.end(), list.begin(), list.end());
    list.clear();
  }
  const std::size_t T = launches_.size();
  std::vector<ProbeTally> part(T);
  team.run("probes", [&](int t) {
    const auto k = static_cast<std::size_t>(t);
    for (std::size_t i = (k + T - first_thread % T) % T; i < crossings_.size(); i += T) {
      const double before = part[k].score, splits_before = part[k].splits;
      trace_one(crossings_[i], gas, model, mover, streams_[k], stacks_[k], part[k]);
      const double score = part[k].score - before;
      part[k].score2 += score * score;
      part[k].most_splits = std::max(part[k].most_splits, part[k].splits - splits_before);
    }
  });
  ProbeTally total;
  for (const ProbeTally& p : part) total.add(p);  // in thread order: the same sum for the same threads
  return total;
}

bool EscapeProbes::window(Probe& p, std::uint32_t c, double gm, std::uint64_t& spare, Engine& rng,
                          ProbeTally& tally) const {
  const double target = window_weight(c, p.vr * p.vr + p.v1 * p.v1 + p.v2 * p.v2 - 2 * gm / p.r);
  if (p.weight < 0.5 * target) {  // roulette: each copy survives with probability weight / target, at the target
    p.copies = passing(p.copies, p.weight / target, rng);
    p.weight = target;
  } else if (p.weight > 2 * target) {  // split: more copies, each of about the target weight (within the budget)
    const double wanted = std::floor(p.weight / target);
    const double factor = std::min(wanted, static_cast<double>(1 + spare / p.copies));
    if (factor < wanted) tally.split_cut += 1;
    if (factor >= 2) {
      const auto f = static_cast<std::uint64_t>(factor);
      spare -= p.copies * (f - 1);
      tally.splits += static_cast<double>(p.copies * (f - 1));
      p.copies *= f;
      p.weight /= factor;
    }
  }
  return p.copies > 0;
}

void EscapeProbes::trace_one(const ProbeLaunch& launch, const GasSnapshot& gas, const CollideVss& model,
                             const KeplerMover& mover, Engine& rng, std::vector<Probe>& stack,
                             ProbeTally& tally) const {
  const double r1 = gas.mesh.r1();
  const auto energy2 = [&](double r, double vr, double vt2) { return vr * vr + vt2 - 2 * mover.gm / r; };
  if (launch.r >= r1) {  // escaped in the very step it crossed r_b
    tally.launches += 1;
    tally.score += 1;
    tally.energy += energy2(launch.r, launch.vr, launch.vt1 * launch.vt1 + launch.vt2 * launch.vt2);
    tally.escapes += 1;
    return;
  }
  std::uint64_t spare = max_launch_copies;  // copies this launch may still make by splitting
  const std::uint32_t S = gas.subcells;
  const Particles& m = gas.molecules;
  const double gm = mover.gm;
  const double r_top = std::nextafter(r1, 0.0);  // the last cell's highest radius
  // Flies p for time h, boundaries aside (a quiet stretch's move: one Kepler solve where long).
  const auto drift = [&](Probe& p, double h) {
    const double scale = mover.advance_long(p.r, p.vr, p.v1 * p.v1 + p.v2 * p.v2, h);
    p.v1 *= scale;
    p.v2 *= scale;
  };
  // Scores the escape of `copies` copies of weight w with twice the specific energy e.
  const auto escape = [&](std::uint64_t copies, double w, double e) {
    tally.score += static_cast<double>(copies) * w;
    tally.energy += static_cast<double>(copies) * w * e;
    tally.escapes += static_cast<double>(copies);
  };
  // Flies p for time h: it stays, escaped at R1 (scored) or fell below r_b (absorption at R0 included).
  enum class Flight { stays, escaped, fell };
  const auto fly = [&](Probe& p, double h) {
    const double vt2 = p.v1 * p.v1 + p.v2 * p.v2;
    double scale = mover.advance(p.r, p.vr, vt2, h);
    if (p.r >= r1) {
      double vt = std::sqrt(vt2) * scale;
      const double vt_moved = vt;
      if (apply_boundaries(p.r, p.vr, vt, r1, gm) == Fate::escaped) {
        escape(p.copies, p.weight, energy2(p.r, p.vr, vt * vt));
        return Flight::escaped;
      }
      if (vt_moved > 0) scale *= vt / vt_moved;  // reflected: v_t follows the mirrored radius
    }
    p.v1 *= scale;
    p.v2 *= scale;
    return p.r >= 1 ? Flight::stays : Flight::fell;  // absorbed at R0
  };
  const auto level_at = [&](double r) { return gas.cell_level[gas.mesh.locate(r)]; };
  const auto period = [&](int level) { return gas.dt * static_cast<double>(1u << level); };
  // The move of one step of `level` from a cell of that level, as the gas makes it (Simulation::move and
  // cross_level): a move that ends in a cell of another level continues by a random whole number of steps
  // (0 .. 2^(into - from) - 1) of the shorter, so that its phase is uniform over the longer (into a coarser level
  // after the step; into a finer one after the step flown again in the finer steps, up to the first to end in a
  // cell finer than the start). No collisions in between, as in the gas: the step's collisions came before.
  // Adds the time flown to `flown`; a probe that ends below r_b fell.
  const auto move = [&](Probe& p, int level, double& flown) {
    const auto step = [&](double h) {
      tally.steps += 1;
      flown += h;
      return fly(p, h);
    };
    const auto spread_phase = [&](int from, int into) {
      if (into <= from) return Flight::stays;
      const auto extra = static_cast<int>(uniform_open(rng) * static_cast<double>(1 << (into - from)));
      return extra > 0 ? step(extra * period(from)) : Flight::stays;
    };
    const Probe start = p;
    const double flown_before = flown;
    Flight flight = step(period(level));
    if (flight == Flight::stays) {
      const int to = level_at(p.r);
      if (to > level) {
        flight = spread_phase(level, to);
      } else if (to < level) {
        p = start;
        flown = flown_before;
        for (int k = 0; k < (1 << (level - to)); ++k) {
          if ((flight = step(period(to))) != Flight::stays) break;
          if (level_at(p.r) < level) break;
        }
        if (flight == Flight::stays) flight = spread_phase(to, level_at(p.r));
      }
    }
    return flight == Flight::stays && p.r < radius_ ? Flight::fell : flight;
  };
  // The crossing molecule itself is in the snapshot (where the move left it): its stand-ins never collide with it
  // (a molecule has N - 1 partners; counted as one, the parent, which shares the probe's velocity, would lengthen
  // every probe's first free flight and, with it, its chance to rise: measured +10%).
  const std::uint32_t parent_cell = gas.mesh.locate(launch.r);
  std::uint32_t parent = UINT32_MAX;  // none
  for (std::uint32_t i = gas.offsets[parent_cell * S]; i < gas.offsets[(parent_cell + 1) * S]; ++i)
    if (m.r[i] == launch.r) {
      parent = i;
      break;
    }
  const auto holds_parent = [&](std::uint32_t from, std::uint32_t to) { return parent >= from && parent < to; };
  // Partners per volume for a probe in cell c (the parent excluded).
  const auto density = [&](std::uint32_t c) {
    const std::uint32_t begin = gas.offsets[c * S], end = gas.offsets[(c + 1) * S];
    const std::uint32_t partners = end - begin - (holds_parent(begin, end) ? 1 : 0);
    return partners * gas.cell_weight[c] / gas.mesh.volume(c);
  };
  const auto majorant = [&](std::uint32_t c, double speed) {
    return std::max(gas.ntc[c].sigma_g_max, model.sigma_g(speed + 3));
  };
  // The number of candidate pairs in a step, Poisson(mean) given at least one (none = e^-mean), by inversion.
  const auto pairs_given_one = [&](double mean, double none) {
    std::uint64_t pairs = 1;
    const double u = none + uniform_open(rng) * (1 - none);
    double term = none * mean, cdf = none + term;
    while (cdf < u && term > 0) {
      term *= mean / static_cast<double>(++pairs);
      cdf += term;
    }
    return pairs;
  };
  // Takes `pairs` candidate pairs in turn for the single copy q in cell c (which holds a partner), each with a
  // partner from q's sub-cell (any of the cell's if the sub-cell holds none) that collides with probability
  // sigma g / bound. The partner keeps its velocity: the gas is not touched. True if any pair collided.
  const auto take_pairs = [&](Probe& q, std::uint32_t c, std::uint64_t pairs, double bound) {
    const double lo = gas.mesh.lo(c), width = gas.mesh.hi(c) - lo;
    const auto sub = std::min(S - 1, static_cast<std::uint32_t>(std::max(0.0, (q.r - lo) * S / width)));
    std::uint32_t from = gas.offsets[c * S + sub], to = gas.offsets[c * S + sub + 1];
    if (to - from <= (holds_parent(from, to) ? 1u : 0u)) {
      from = gas.offsets[c * S];
      to = gas.offsets[(c + 1) * S];
    }
    const std::uint32_t skip = holds_parent(from, to) ? 1 : 0;
    bool collided = false;
    for (std::uint64_t k = 0; k < pairs; ++k) {
      std::uint32_t j = from + static_cast<std::uint32_t>(uniform_open(rng) * (to - from - skip));
      if (skip == 1 && j >= parent) ++j;
      // The partner of its last collision as that collision left it (the snapshot still holds its velocity before).
      const bool again = j == q.partner;
      double wr = again ? q.partner_vr : m.vr[j], w1 = again ? q.partner_v1 : m.vt1[j];
      double w2 = again ? q.partner_v2 : m.vt2[j];
      const double dr = q.vr - wr, d1 = q.v1 - w1, d2 = q.v2 - w2;
      const double sg = model.sigma_g(std::sqrt(dr * dr + d1 * d1 + d2 * d2));
      if (sg > bound) tally.clamped += 1;
      const int times = ntc_collisions(sg, bound, rng);  // as collide_cell's
      if (times == 0) continue;
      for (int k = 0; k < times; ++k) {
        double gr = q.vr - wr, g1 = q.v1 - w1, g2 = q.v2 - w2;
        const double cr = 0.5 * (q.vr + wr), c1 = 0.5 * (q.v1 + w1), c2 = 0.5 * (q.v2 + w2);
        model.scatter(gr, g1, g2, rng);
        q.vr = cr + 0.5 * gr;
        q.v1 = c1 + 0.5 * g1;
        q.v2 = c2 + 0.5 * g2;
        wr = cr - 0.5 * gr;
        w1 = c1 - 0.5 * g1;
        w2 = c2 - 0.5 * g2;
      }
      q.partner = j;
      q.partner_vr = wr;
      q.partner_v1 = w1;
      q.partner_v2 = w2;
      collided = true;
    }
    return collided;
  };
  // A copy that collided goes on alone, from the stack. With the energy window it meets the window at once (its
  // energy changed; most lose theirs and are rouletted before they take memory: a split record near the
  // exobase can hold up to the launch's budget of copies).
  const auto set_aside = [&](Probe& q, std::uint32_t c) {
    q.collided = true;
    if (energy_split_ == 0 || window(q, c, gm, spare, rng, tally)) stack.push_back(q);
  };
  // The collisions of one gas step in cell c, as NTC gives them to one molecule more there: each copy is in
  // Poisson(density * bound * dt) candidate pairs, each colliding with probability sigma g / bound. Copies that
  // collide go on alone (the last one as p itself).
  const auto collide = [&](Probe& p, std::uint32_t c, double dt) {
    const double density_c = density(c);
    if (density_c == 0) return;
    const double bound = majorant(c, std::sqrt(p.vr * p.vr + p.v1 * p.v1 + p.v2 * p.v2));
    const double mean = density_c * bound * dt;
    const double none = std::exp(-mean);
    const std::uint64_t hit = passing(p.copies, 1 - none, rng);  // copies in at least one candidate pair
    std::uint64_t left = p.copies;
    for (std::uint64_t h = 0; h < hit; ++h) {
      Probe q = p;
      q.copies = 1;
      if (!take_pairs(q, c, pairs_given_one(mean, none), bound)) continue;  // still one of p's copies
      if (--left == 0) {  // the last copy: it goes on here
        p = q;
        return;
      }
      set_aside(q, c);
    }
    p.copies = left;
  };
  // A quiet stretch: where the next gas steps of p hold few candidate pairs (thin gas, most of a bound probe's
  // flight), they are flown as one flight and the candidates drawn against a majorant over the stretch's radii
  // (the null-collision method on the gas's step lattice): each copy's first step with a candidate is drawn
  // directly, moved to, and its candidates thinned to the density there. The collisions keep the law of the
  // steps (the gas's order, collisions at step starts); only the moves between them are merged, and the weight
  // window and age roulette wait for the stretch's end (both keep every expectation wherever they are played).
  // A stretch is shorter than half a radial period (so at most one turning point bounds its radii) and stays
  // inside one step level; it may end with the probe's fall below r_b or its escape at R1 (the steps after that
  // hold no collisions: a copy whose candidate step starts beyond is gone), never with a return from R1 or a dip
  // below r_b and back. Returns the gas steps flown (p.copies = 0: every copy left it, by a collision or a
  // boundary), 0 where no stretch of two steps fits.
  const auto stretch = [&](Probe& p, std::uint32_t c, int level, double step) -> std::uint64_t {
    const double vt2 = p.v1 * p.v1 + p.v2 * p.v2, v2 = p.vr * p.vr + vt2;
    const double e2 = v2 - 2 * gm / p.r, ang2 = p.r * p.r * vt2;
    const double local = collisions_ ? density(c) * majorant(c, std::sqrt(v2)) * step : 0;
    double most = local > 0 ? quiet_candidates / local : static_cast<double>(max_stretch);
    if (e2 < 0) {  // half a radial period at most (0.45): one turning point
      const double a = -gm / e2;
      most = std::min(most, 0.45 * 2 * M_PI * a * std::sqrt(a / gm) / step);
    }
    // Tries start at the probe's reach, so that where stretches keep failing (near R1, a level boundary, a dip
    // below r_b) a step costs a try or two, not a halving from 2^20 each time.
    auto J = static_cast<std::uint64_t>(std::min(most, static_cast<double>(p.reach)));
    const std::uint64_t first_try = J;
    // 1/r of the turning points: roots of e2 + 2 gm s - ang2 s^2.
    const double disc = std::sqrt(std::max(gm * gm + e2 * ang2, 0.0));
    const double r_peri = ang2 > 0 ? ang2 / (gm + disc) : 0.0;
    const double r_apo = ang2 > 0 && gm > disc ? ang2 / (gm - disc) : INFINITY;
    for (; J >= 2; J /= 2) {
      Probe q = p;
      drift(q, static_cast<double>(J) * step);
      tally.steps += 1;
      double r_lo = std::min(p.r, q.r), r_hi = std::max(p.r, q.r);
      if (p.vr <= 0 && q.vr >= 0) r_lo = std::min(r_lo, r_peri);
      if (p.vr >= 0 && q.vr <= 0) r_hi = std::max(r_hi, r_apo);
      const bool falls = q.r < radius_, escapes = q.r >= r1;
      if (escapes && e2 <= 0) continue;      // a return from R1
      if (!falls && r_lo < radius_) continue;  // a dip below r_b and back
      if (!escapes && r_hi >= r1) continue;   // a return from R1 before the stretch's end
      if (r_lo < 0.5) continue;                // a fall deep below R0 (and never through r = 0)
      // Levels down to the lowest radius: a fall into a cell of a shorter step is flown again in that step.
      const std::uint32_t c_lo = gas.mesh.locate(std::max(r_lo, 1.0)), c_hi = gas.mesh.locate(std::min(r_hi, r_top));
      const std::uint32_t c_b = gas.mesh.locate(std::max(r_lo, radius_));
      double dmax = 0, sgmax = 0;
      bool one_level = true;
      for (std::uint32_t k = c_lo; k <= c_hi && one_level; ++k) {
        one_level = gas.cell_level[k] == level;
        if (k < c_b) continue;  // below r_b: no collisions
        dmax = std::max(dmax, density(k));
        sgmax = std::max(sgmax, gas.ntc[k].sigma_g_max);
      }
      if (!one_level) continue;
      const double bound = std::max(sgmax, model.sigma_g(std::sqrt(e2 + 2 * gm / std::max(r_lo, radius_)) + 3));
      const double mean = collisions_ ? dmax * bound * step : 0;  // majorant candidates per step and copy
      if (mean * static_cast<double>(J) > 2 * quiet_candidates) continue;
      // Copies with a candidate somewhere in the stretch; the others fly it together.
      const std::uint64_t busy = mean > 0 ? p.copies - passing(p.copies, std::exp(-mean * static_cast<double>(J)), rng) : 0;
      std::uint64_t quiet = p.copies - busy;
      const double none = std::exp(-mean);
      for (std::uint64_t b = 0; b < busy; ++b) {
        std::uint64_t from = 0;  // the stretch's steps from here on hold a candidate (given, for the first)
        bool gone = false;
        do {
          // The first of the steps [from, J) with a candidate, given one: a truncated geometric law, by inversion.
          const double rest = static_cast<double>(J - from);
          const double x = -std::log1p(-uniform_open(rng) * -std::expm1(-mean * rest)) / mean;
          const std::uint64_t k = from + std::min(J - from - 1, static_cast<std::uint64_t>(x));
          Probe at = p;
          at.copies = 1;
          drift(at, static_cast<double>(k) * step);
          tally.steps += 1;
          gone = true;
          if (at.r < radius_) break;  // it fell before step k
          if (at.r >= r1) {           // it escaped before step k
            escape(1, at.weight, e2);
            break;
          }
          const std::uint32_t ck = gas.mesh.locate(at.r);
          const double dk = density(ck);
          if (dk > 0 && take_pairs(at, ck, pairs_given_one(mean, none), bound * dmax / dk)) {
            at.age += static_cast<double>(k) * step;
            set_aside(at, ck);  // its move of step k is next
            break;
          }
          gone = false;
          from = k + 1;
        } while (from < J && uniform_open(rng) < -std::expm1(-mean * static_cast<double>(J - from)));
        if (!gone) ++quiet;  // no candidate collided: still one of p's copies
      }
      if (!falls && !escapes) tally.stretched += static_cast<double>(J);  // the others' last steps are unknown
      if (escapes) escape(quiet, p.weight, e2);
      q.copies = falls || escapes ? 0 : quiet;
      q.age += static_cast<double>(J) * step;
      q.reach = std::min(4 * J, max_stretch);
      p = q;
      return J;
    }
    p.reach = std::max<std::uint64_t>(4, first_try / 16);
    return 0;
  };
  stack.clear();
  Probe first{launch.r, launch.vr, launch.vt1, launch.vt2, 1.0, 0.0, 1, false, max_stretch, UINT32_MAX, 0, 0, 0};
  if (!window(first, parent_cell, gm, spare, rng, tally)) return;
  tally.launches += 1;
  stack.push_back(first);
  while (!stack.empty()) {
    Probe p = stack.back();
    stack.pop_back();
    // The gas's own step, in the gas's order: the collisions where the move left the molecule, then the next move.
    // A probe is the crossing molecule's double through the same discretization, so that the chance it escapes
    // is that of a real molecule of the simulation (a finer step of its own gave the probes up to +8% at
    // lambda0 = 8, Kn0 = 0.03, shrinking only as the gas's own step and cells were refined: paper.md).
    for (;;) {
      const std::uint32_t c = gas.mesh.locate(p.r);
      const int level = gas.cell_level[c];
      const double cell_dt = period(level);
      if (!p.collided && stretch(p, c, level, cell_dt) > 0) {
        if (p.copies == 0) break;  // every copy left on the way: collided (they go on alone), fell or escaped
      } else {
        if (!p.collided && collisions_) collide(p, c, cell_dt);
        p.collided = false;
        double flown = 0;
        if (move(p, level, flown) != Flight::stays) break;
        p.age += flown;
      }
      if (p.age > max_life) {  // each copy survives 1 in 2, with twice the weight
        tally.aged += 1;
        p.weight *= 2;
        p.age = 0;
        if ((p.copies = passing(p.copies, 0.5, rng)) == 0) break;
      }
      if (!window(p, gas.mesh.locate(p.r), gm, spare, rng, tally)) break;
    }
  }
}

}  // namespace kinescape::dsmc
