#include "kinescape/dsmc/thread_team.hpp"

#include <doctest/doctest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

using kinescape::dsmc::ThreadTeam;

TEST_CASE("a team runs the task once per thread each phase, and only a timed team keeps phase times") {
  for (const bool timed : {false, true}) {
    ThreadTeam team(3, timed);
    std::vector<std::atomic<int>> calls(3);
    for (int phase = 0; phase < 4; ++phase) team.run("count", [&](int t) { calls[static_cast<std::size_t>(t)] += 1; });
    for (const auto& c : calls) CHECK(c.load() == 4);
    CHECK(team.timed() == timed);
    CHECK(team.phase_times().size() == (timed ? 1u : 0u));
  }
}

TEST_CASE("a timed team's phase wall time covers its busiest thread, and each thread's time is its own") {
  ThreadTeam team(2, true);
  constexpr int runs = 3;
  for (int k = 0; k < runs; ++k)
    team.run("thread 1 sleeps", [](int t) {
      if (t == 1) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    });
  team.run("other", [](int) {});
  const auto& times = team.phase_times();
  REQUIRE(times.size() == 2);
  const auto& sleeps = times.at("thread 1 sleeps");
  CHECK(sleeps.runs == runs);
  REQUIRE(sleeps.busy.size() == 2);
  CHECK(sleeps.busy[1] >= runs * 5e-3);  // sleep_for sleeps at least as long as asked
  CHECK(sleeps.busy[0] < sleeps.busy[1]);
  CHECK(sleeps.wall >= sleeps.busy[1]);  // the wall clock opens before and closes after every thread's task
  CHECK(times.at("other").runs == 1);
}

TEST_CASE("a barrier inside a task holds every thread until all have written, round after round") {
  constexpr int threads = 3, rounds = 200;
  ThreadTeam team(threads);
  std::vector<int> written(threads, -1);
  std::atomic<int> mismatches{0};
  team.run("rounds", [&](int t) {
    for (int round = 0; round < rounds; ++round) {
      written[static_cast<std::size_t>(t)] = round;
      team.barrier(t);
      for (const int w : written) mismatches += w != round;  // every thread's write of this round, none of the next
      team.barrier(t);
    }
  });
  CHECK(mismatches.load() == 0);
}

TEST_CASE("a timed team does not count a wait at a barrier as busy time") {
  ThreadTeam team(2, true);
  constexpr int runs = 3;
  for (int k = 0; k < runs; ++k)
    team.run("thread 0 waits for thread 1", [&](int t) {
      if (t == 1) std::this_thread::sleep_for(std::chrono::milliseconds(5));
      team.barrier(t);
    });
  const auto& times = team.phase_times().at("thread 0 waits for thread 1");
  CHECK(times.busy[1] >= runs * 5e-3);
  CHECK(times.busy[0] < times.busy[1] / 2);  // thread 0 did nothing but wait
}
