#include "kinescape/dsmc/thread_team.hpp"

#include <algorithm>
#include <chrono>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace kinescape::dsmc {

namespace {

void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#endif
}

/// Waits until `value` differs from `old`: spins for about 50 us, then sleeps on the atomic.
template <class T>
T wait_while_equal(const std::atomic<T>& value, T old) {
  using clock = std::chrono::steady_clock;
  const auto deadline = clock::now() + std::chrono::microseconds(50);
  for (int k = 0;; ++k) {
    const T now = value.load(std::memory_order_acquire);
    if (now != old) return now;
    cpu_relax();
    if (k % 64 == 63 && clock::now() > deadline) break;
  }
  for (;;) {
    value.wait(old, std::memory_order_acquire);
    const T now = value.load(std::memory_order_acquire);
    if (now != old) return now;
  }
}

}  // namespace

ThreadTeam::ThreadTeam(int threads, bool timed) : timed_(timed), waited_(static_cast<std::size_t>(std::max(threads, 1)), 0.0) {
  for (int t = 1; t < threads; ++t) workers_.emplace_back([this, t] { work(t); });
}

ThreadTeam::~ThreadTeam() {
  stop_.store(true, std::memory_order_release);
  generation_.fetch_add(1, std::memory_order_acq_rel);
  generation_.notify_all();
  for (auto& w : workers_) w.join();
}

void ThreadTeam::start_phase() {
  pending_.store(static_cast<int>(workers_.size()), std::memory_order_relaxed);
  generation_.fetch_add(1, std::memory_order_acq_rel);  // publishes the task with the count
  generation_.notify_all();
}

void ThreadTeam::finish_phase() {
  for (int left = pending_.load(std::memory_order_acquire); left != 0;) left = wait_while_equal(pending_, left);
}

void ThreadTeam::barrier(int t) {
  if (workers_.empty()) return;
  const double begin = timed_ ? now() : 0;
  // The round cannot change before this thread arrives; the last to arrive resets the count for the next
  // barrier before it releases the others (the release orders the two).
  const std::uint64_t round = barrier_round_.load(std::memory_order_acquire);
  if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == size()) {
    arrived_.store(0, std::memory_order_relaxed);
    barrier_round_.fetch_add(1, std::memory_order_acq_rel);
    barrier_round_.notify_all();
  } else {
    wait_while_equal(barrier_round_, round);
  }
  if (timed_) waited_[static_cast<std::size_t>(t)] += now() - begin;
}

void ThreadTeam::work(int t) {
  std::uint64_t seen = 0;
  for (;;) {
    seen = wait_while_equal(generation_, seen);
    if (stop_.load(std::memory_order_acquire)) return;
    invoke_(context_, t);
    if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) pending_.notify_one();
  }
}

}  // namespace kinescape::dsmc
