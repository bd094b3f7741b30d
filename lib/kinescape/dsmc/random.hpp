#pragma once
// Random streams of the engine: Boost.Random's 64-bit Mersenne Twister, one stream per thread
// (and one for the source), each seeded from the run seed and the stream id, so a run is
// reproducible for a given seed and thread count.
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <boost/random/seed_seq.hpp>

#include <cstdint>

namespace kinescape::dsmc {

using Engine = boost::random::mt19937_64;

/// Stream `stream` of run seed `seed`: distinct seed sequences give independent MT states.
inline Engine make_stream(std::uint64_t seed, std::uint64_t stream) {
  const std::uint32_t words[4] = {static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                                  static_cast<std::uint32_t>(stream), static_cast<std::uint32_t>(stream >> 32)};
  boost::random::seed_seq seq(words, words + 4);
  return Engine(seq);
}

/// Uniform double in (0, 1): 53 random bits, never 0 (safe under log).
inline double uniform_open(Engine& e) { return (static_cast<double>(e() >> 11) + 0.5) * 0x1.0p-53; }

/// Standard normal deviate (Boost's ziggurat).
inline double standard_normal(Engine& e) {
  boost::random::normal_distribution<double> normal;
  return normal(e);
}

}  // namespace kinescape::dsmc
