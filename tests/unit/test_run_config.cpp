#include "kinescape/dsmc/run_config.hpp"

#include <doctest/doctest.h>

using kinescape::dsmc::RunConfig;

namespace {

RunConfig resolved(double lambda0, double particles_per_cell = 30, int warmup_split = 0, bool collisions = true,
                   double kn0 = 0.01) {
  RunConfig c;
  c.lambda0 = lambda0;
  c.kn0 = kn0;
  c.r1 = 12;
  c.particles_per_cell = particles_per_cell;
  c.warmup_split = warmup_split;
  c.collisions = collisions;
  c.resolve();
  return c;
}

}  // namespace

TEST_CASE("the default coarse warm-up keeps six molecules per n0-cell and carries no known bias") {
  const RunConfig c = resolved(2.5);
  CHECK(c.warmup_split == 5);
  CHECK(c.known_bias().empty());
  CHECK(resolved(3, 60).warmup_split == 10);
  CHECK(resolved(3, 300).warmup_split == 15);  // capped
  CHECK(resolved(3, 10).warmup_split == 1);    // too few molecules to coarsen
}

TEST_CASE("no coarse warm-up where the flow settles fast or the gas is bound") {
  CHECK(resolved(1.5).warmup_split == 1);
  CHECK(resolved(8).warmup_split == 1);
  CHECK(resolved(3, 30, 0, false).warmup_split == 1);
}

TEST_CASE("a coarser warm-up than six molecules per cell is named as a known bias") {
  const std::string bias = resolved(2.5, 30, 15).known_bias();
  CHECK(bias.find("warmup-split = 15 leaves 2 molecules per cell") != std::string::npos);
  CHECK(resolved(2.5, 30, 6).known_bias().find("leaves 5 molecules") != std::string::npos);
  CHECK(resolved(2.5, 30, 5).known_bias().empty());
}

TEST_CASE("a collisional gas that fills slowly waits slow_fill_time before sampling, one crossing elsewhere") {
  CHECK(resolved(10).min_transient == RunConfig::slow_fill_time);
  CHECK(resolved(3, 30, 0, true, 0.1).min_transient == RunConfig::slow_fill_time);
  CHECK(resolved(10, 30, 0, true, 1).min_transient == 13);   // no collisional layer: one crossing, 2 + (R1 - 1)
  CHECK(resolved(10, 30, 0, false).min_transient == 13);     // collisionless
  CHECK(resolved(1).min_transient == 13);                    // lambda0 <= 1.5: the outflow settles in a crossing
  RunConfig short_domain;
  short_domain.lambda0 = 10;
  short_domain.kn0 = 0.01;
  short_domain.r1 = 2;
  short_domain.max_transient = 100;
  short_domain.resolve();
  CHECK(short_domain.min_transient == 100);  // never beyond the allowed transient
}

TEST_CASE("sampling before slow_fill_time where it applies is named as a known bias, and biases add up") {
  RunConfig c;
  c.lambda0 = 10;
  c.kn0 = 0.1;
  c.r1 = 12;
  c.min_transient = 50;
  c.resolve();
  CHECK(c.known_bias().find("min-transient = 50 R0/C0 is below 400") != std::string::npos);
  c.kn0 = 1;  // no collisional layer: no bias
  CHECK(c.known_bias().empty());
  RunConfig both;
  both.lambda0 = 3;
  both.kn0 = 0.01;
  both.r1 = 12;
  both.min_transient = 100;
  both.warmup_split = 15;
  both.resolve();
  const std::string bias = both.known_bias();
  CHECK(bias.find("warmup-split = 15 leaves 2") == 0);
  CHECK(bias.find("; min-transient = 100 R0/C0") != std::string::npos);
}
