// Checkpoints: the complete state of a Simulation between two steps, so that a resumed run
// continues bit for bit (same seed and threads give the same bytes as an uninterrupted run).
// Format: magic, format version, the effective configuration (JSON), then every state field in a
// fixed order; doubles are stored as raw bytes, random engines in Boost's text form.
#include "kinescape/dsmc/simulation.hpp"
#include "kinescape/dsmc/source.hpp"
#include "kinescape/error.hpp"

#include <cstring>
#include <istream>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace kinescape::dsmc {

namespace {

constexpr char magic[8] = {'K', 'S', 'C', 'K', 'P', 'T', '1', '1'};

class Writer {
 public:
  explicit Writer(std::ostream& o) : out_(o) {}
  template <class T>
  void pod(const T& v) {
    out_.write(reinterpret_cast<const char*>(&v), sizeof v);
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    pod(static_cast<std::uint64_t>(v.size()));
    out_.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
  }
  void text(const std::string& s) {
    pod(static_cast<std::uint64_t>(s.size()));
    out_.write(s.data(), static_cast<std::streamsize>(s.size()));
  }
  void engine(const Engine& e) {
    std::ostringstream ss;
    ss << e;
    text(ss.str());
  }

 private:
  std::ostream& out_;
};

class Reader {
 public:
  explicit Reader(std::istream& i) : in_(i) {}
  template <class T>
  void pod(T& v) {
    in_.read(reinterpret_cast<char*>(&v), sizeof v);
    check();
  }
  template <class T>
  void vec(std::vector<T>& v) {
    std::uint64_t n = 0;
    pod(n);
    if (n > (std::uint64_t{1} << 36)) throw InputError("checkpoint is corrupt (vector of " + std::to_string(n) + ")");
    v.resize(n);
    in_.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
    check();
  }
  std::string text() {
    std::uint64_t n = 0;
    pod(n);
    if (n > (std::uint64_t{1} << 30)) throw InputError("checkpoint is corrupt (text of " + std::to_string(n) + ")");
    std::string s(n, '\0');
    in_.read(s.data(), static_cast<std::streamsize>(n));
    check();
    return s;
  }
  void engine(Engine& e) {
    std::istringstream ss(text());
    ss >> e;
    // Boost's reader sets failbit when it meets the end of the text; only a failure before it is corrupt.
    if (ss.bad() || (ss.fail() && !ss.eof())) throw InputError("checkpoint is corrupt (random engine state)");
  }

 private:
  void check() {
    if (!in_) throw InputError("checkpoint is truncated or unreadable");
  }
  std::istream& in_;
};

/// Configuration fields that must match for a resume; run-control limits (max-time) may change.
nlohmann::json resume_identity(const RunConfig& c) {
  auto j = c.to_json();
  j.erase("max_time");
  return j;
}

template <class IO, class Moments>
void moments(IO& io, Moments& m) {
  io.vec(m.s0);
  io.vec(m.vr);
  io.vec(m.vr2);
  io.vec(m.vr3);
  io.vec(m.vt2);
  io.vec(m.vr_vt2);
  io.pod(m.steps);
}

}  // namespace

// The field list is written once, for both directions, so save and load cannot drift apart.
#define KINESCAPE_CHECKPOINT_FIELDS(io, self)                                                         \
  io.vec(self.parts_.r);                                                                             \
  io.vec(self.parts_.vr);                                                                            \
  io.vec(self.parts_.vt1);                                                                           \
  io.vec(self.parts_.vt2);                                                                           \
  io.vec(self.key_);                                                                                 \
  io.vec(self.offsets_);                                                                             \
  io.vec(self.ntc_);                                                                                 \
  for (auto& e : self.streams_) io.engine(e);                                                        \
  io.engine(self.source_stream_);                                                                    \
  io.pod(self.weight_);                                                                              \
  io.pod(self.dt_);                                                                                  \
  io.vec(self.cell_level_);                                                                          \
  io.vec(self.cell_zone_);                                                                           \
  io.pod(self.dt_collision_time_);                                                                   \
  io.pod(self.time_);                                                                                \
  io.pod(self.inject_carry_);                                                                        \
  io.pod(self.phase_);                                                                               \
  io.pod(self.emitted_);                                                                             \
  io.pod(self.escaped_);                                                                             \
  io.pod(self.absorbed_);                                                                            \
  io.pod(self.escaped_energy_);                                                                      \
  io.pod(self.collisions_);                                                                          \
  io.pod(self.particle_steps_);                                                                      \
  moments(io, self.window_);                                                                         \
  moments(io, self.sampling_);                                                                       \
  moments(io, self.last_window_);                                                                    \
  io.pod(self.window_escaped_);                                                                      \
  io.pod(self.window_energy_);                                                                       \
  io.pod(self.window_time_);                                                                         \
  io.vec(self.sep_sum_);                                                                             \
  io.vec(self.sep_count_);                                                                           \
  io.vec(self.phi_batches_.values);                                                                  \
  io.vec(self.energy_batches_.values);                                                               \
  io.vec(self.batch_end_times_);                                                                     \
  io.vec(self.n_batch_sum_);                                                                         \
  io.vec(self.n_batch_sq_);                                                                          \
  io.vec(self.flux_batch_sum_);                                                                      \
  io.vec(self.flux_batch_sq_);                                                                       \
  io.pod(self.verdict_.steady);                                                                      \
  io.pod(self.verdict_.phi);                                                                         \
  io.pod(self.verdict_.phi_err);                                                                     \
  io.pod(self.verdict_.phi_change);                                                                  \
  io.pod(self.verdict_.phi_change_err);                                                              \
  io.pod(self.verdict_.max_flux_deviation);                                                          \
  io.pod(self.verdict_.max_flux_deviation_sigma);                                                    \
  io.pod(self.verdict_.baseline);                                                                    \
  io.pod(self.verdict_.baseline_phi_change);                                                         \
  io.pod(self.verdict_.max_content_change);                                                          \
  io.pod(self.verdict_.max_content_change_sigma);                                                    \
  io.pod(self.batches_stationary_);                                                                  \
  io.pod(self.sampling_restarts_);                                                                   \
  io.pod(self.remeshed_);                                                                            \
  io.pod(self.transient_steady_);                                                                    \
  io.pod(self.out_of_time_);                                                                         \
  io.pod(self.transient_time_);                                                                      \
  io.pod(self.wall_before_);                                                                         \
  io.pod(self.warmup_split_);                                                                        \
  io.pod(self.warmup_time_);                                                                         \
  for (auto& h : self.histograms_) io.vec(h.counts);                                                 \
  self.probes_.serialize(io);                                                                        \
  io.pod(self.window_probe_score_);                                                                  \
  io.pod(self.window_probe_energy_);                                                                 \
  io.pod(self.probe_tally_);                                                                         \
  io.vec(self.direct_batches_.values);                                                               \
  self.monitor_.serialize(io);

void Simulation::save(std::ostream& out) const {
  // Saved between steps only: a move run ahead would be lost (next_step_is_plain() is false at every boundary).
  if (moved_ahead_) throw std::logic_error("checkpoint asked for in the middle of a step");
  Writer w(out);
  out.write(magic, sizeof magic);
  w.text(resume_identity(config_).dump());
  w.vec(mesh_.edges());
  auto& self = const_cast<Simulation&>(*this);  // the shared field list takes mutable references
  KINESCAPE_CHECKPOINT_FIELDS(w, self)
  if (!out) throw InputError("checkpoint could not be written");
}

void Simulation::load(std::istream& in) {
  char m[sizeof magic];
  in.read(m, sizeof m);
  if (!in || std::memcmp(m, magic, 6) != 0) throw InputError("not a kinescape checkpoint (bad magic)");
  if (std::memcmp(m, magic, sizeof magic) != 0)
    throw InputError("checkpoint format " + std::string(m + 6, 2) + " is from another kinescape version (this one reads " +
                     std::string(magic + 6, 2) + "): start the run afresh");
  Reader r(in);
  const auto identity = nlohmann::json::parse(r.text());
  if (identity != resume_identity(config_))
    throw InputError("checkpoint belongs to another configuration (saved " + identity.dump() + ")");
  std::vector<double> edges;
  r.vec(edges);
  adopt_mesh(ShellMesh(std::move(edges)));
  auto& self = *this;
  KINESCAPE_CHECKPOINT_FIELDS(r, self)
  self.apply_levels();
  // The weight may have changed since construction (a warm-up split, weight zones).
  self.monitor_.rescale(self.weight_ * self.zone_factor_.back() / source_rate);
}

#undef KINESCAPE_CHECKPOINT_FIELDS

}  // namespace kinescape::dsmc
