#include "kinescape/dsmc/run_config.hpp"

#include <doctest/doctest.h>

using kinescape::dsmc::RunConfig;

namespace {

/// The RunConfig fields these tests vary, at R1 = 12 and Kn0 = 0.01 unless given.
struct Case {
  double lambda0 = 0;
  double kn0 = 0.01;
  double r1 = 12;
  double particles_per_cell = 30;
  int warmup_split = 0;
  bool collisions = true;
  double min_transient = 0;
  double max_transient = 0;
  double min_fine_time = 0;
};

RunConfig resolved(const Case& k) {
  RunConfig c;
  c.lambda0 = k.lambda0;
  c.kn0 = k.kn0;
  c.r1 = k.r1;
  c.particles_per_cell = k.particles_per_cell;
  c.warmup_split = k.warmup_split;
  c.collisions = k.collisions;
  c.min_transient = k.min_transient;
  c.max_transient = k.max_transient;
  c.min_fine_time = k.min_fine_time;
  c.resolve();
  return c;
}

}  // namespace

TEST_CASE("the default coarse warm-up keeps six molecules per n0-cell and carries no known bias") {
  const RunConfig c = resolved({.lambda0 = 2.5});
  CHECK(c.warmup_split == 5);
  CHECK(c.known_bias().empty());
  CHECK(resolved({.lambda0 = 3, .particles_per_cell = 60}).warmup_split == 10);
  CHECK(resolved({.lambda0 = 3, .particles_per_cell = 300}).warmup_split == 15);  // capped
  CHECK(resolved({.lambda0 = 3, .particles_per_cell = 10}).warmup_split == 1);    // too few molecules to coarsen
}

TEST_CASE("no coarse warm-up where the flow settles fast or the gas is bound") {
  CHECK(resolved({.lambda0 = 1.5}).warmup_split == 1);
  CHECK(resolved({.lambda0 = 8}).warmup_split == 1);
  CHECK(resolved({.lambda0 = 3, .collisions = false}).warmup_split == 1);
}

TEST_CASE("a coarser warm-up than six molecules per cell is named as a known bias") {
  const std::string bias = resolved({.lambda0 = 2.5, .warmup_split = 15}).known_bias();
  CHECK(bias.find("warmup-split = 15 leaves 2 molecules per cell") != std::string::npos);
  CHECK(resolved({.lambda0 = 2.5, .warmup_split = 6}).known_bias().find("leaves 5 molecules") != std::string::npos);
  CHECK(resolved({.lambda0 = 2.5, .warmup_split = 5}).known_bias().empty());
}

TEST_CASE("a collisional gas that fills slowly waits slow_fill_time before sampling, one crossing elsewhere") {
  CHECK(resolved({.lambda0 = 10}).min_transient == RunConfig::slow_fill_time);
  CHECK(resolved({.lambda0 = 3, .kn0 = 0.1}).min_transient == RunConfig::slow_fill_time);
  // One crossing, 2 + (R1 - 1): no collisional layer; collisionless; lambda0 <= 1.5 (the outflow settles in it).
  CHECK(resolved({.lambda0 = 10, .kn0 = 1}).min_transient == 13);
  CHECK(resolved({.lambda0 = 10, .collisions = false}).min_transient == 13);
  CHECK(resolved({.lambda0 = 1}).min_transient == 13);
  // Never beyond the allowed transient.
  CHECK(resolved({.lambda0 = 10, .r1 = 2, .max_transient = 100}).min_transient == 100);
}

TEST_CASE("sampling before slow_fill_time where it applies is named as a known bias, and biases add up") {
  CHECK(resolved({.lambda0 = 10, .kn0 = 0.1, .min_transient = 50}).known_bias().find(
            "min-transient = 50 R0/C0 is below 400") != std::string::npos);
  CHECK(resolved({.lambda0 = 10, .kn0 = 1, .min_transient = 50}).known_bias().empty());  // no collisional layer
  const std::string bias = resolved({.lambda0 = 3, .warmup_split = 15, .min_transient = 100}).known_bias();
  CHECK(bias.find("warmup-split = 15 leaves 2") == 0);
  CHECK(bias.find("; min-transient = 100 R0/C0") != std::string::npos);
}

TEST_CASE("after a coarse warm-up the full-resolution gas runs fine_settle_time, and less is a known bias") {
  CHECK(resolved({.lambda0 = 3}).min_fine_time == RunConfig::fine_settle_time);
  CHECK(resolved({.lambda0 = 10}).min_fine_time == 0);  // no warm-up
  CHECK(resolved({.lambda0 = 3, .min_fine_time = 10}).known_bias().find("min-fine-time = 10 R0/C0 is below 300") == 0);
  CHECK(resolved({.lambda0 = 3, .min_fine_time = 400}).known_bias().empty());
  CHECK(resolved({.lambda0 = 3, .warmup_split = 1, .min_fine_time = 10}).known_bias().empty());  // no warm-up
}

TEST_CASE("a run.json written before min_fine_time existed reads back with the ~10 R0/C0 it had after its warm-up") {
  nlohmann::json j = resolved({.lambda0 = 3}).to_json();
  j.erase("min_fine_time");
  CHECK(RunConfig::from_json(j).min_fine_time == 10);
  CHECK_FALSE(RunConfig::from_json(j).known_bias().empty());
  j["warmup_split"] = 1;
  CHECK(RunConfig::from_json(j).min_fine_time == 0);
}


TEST_CASE("weight zones take a power of 2 and no escape probes, and a run.json from before them reads back with one weight") {
  const auto message = [](int zones, int probes) {
    RunConfig c;
    c.lambda0 = 10;
    c.weight_zones = zones;
    c.escape_probes = probes;
    try {
      c.resolve();
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(message(16, 0).empty());
  CHECK(message(12, 0) == "weight-zones = 12 is not a power of 2 (accepted: 1, 2, 4, ..., 1024)");
  CHECK(message(2048, 0).starts_with("weight-zones = 2048 is out of range"));
  CHECK(message(16, 8) == "weight-zones = 16 with escape-probes = 8: the probes launch at one weight (accepted: one of the two)");
  nlohmann::json j = resolved({.lambda0 = 10}).to_json();
  j.erase("weight_zones");
  j.erase("weight_zone_depth");
  CHECK(RunConfig::from_json(j).weight_zones == 1);
  CHECK(RunConfig::from_json(j).weight_zone_depth == RunConfig{}.weight_zone_depth);
}

TEST_CASE("the automatic start is hydrostatic for a bound collisional gas only") {
  CHECK(resolved({.lambda0 = 3}).initial_state == "barometric");
  CHECK(resolved({.lambda0 = 2.5}).initial_state == "empty");
  // Without collisions nothing would empty the hydrostatic gas's bound orbits above R0.
  CHECK(resolved({.lambda0 = 5, .collisions = false}).initial_state == "empty");
}
