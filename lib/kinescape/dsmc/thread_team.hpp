#pragma once
// A fixed team of threads for the DSMC step's parallel phases (move, sort, collide): run(phase, task) calls
// task(t) for t = 0 .. size()-1, t = 0 on the caller, and returns when all are done; inside a task, barrier(t)
// waits until every thread's task has reached it (cheaper than ending the phase). A timed team also adds up,
// per phase name, the phase's wall time and each thread's time in its task (what `KINESCAPE_PHASE_TIMES=1
// kinescape run ...` prints; waits at barriers are not busy): a phase's wall time beyond its busiest thread's is
// hand-off and per-run imbalance.
//
// Why not OpenMP: a step has four short phases (tens of microseconds at a few thousand molecules), and
// libgomp's waiting threads either spin without bound (stalling everything else on a shared 2-core
// machine: measured 40x slower beside two busy processes) or sleep in the kernel, whose wake-up on these
// virtual machines cost ~40 us a phase (measured: 2 threads slower than 1 at lambda0 = 10, Kn0 = 0.01).
// Here a waiting thread spins for a bounded ~50 us, then sleeps on the atomic (a futex): fast hand-offs
// between back-to-back phases, and no more than that wasted per wait when the cores are shared.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

namespace kinescape::dsmc {

/// Seconds in the runs of one phase of a timed team.
struct PhaseTimes {
  std::uint64_t runs = 0;
  double wall = 0;           // on the calling thread, from the start of the hand-off to the last thread's end
  std::vector<double> busy;    // per thread: in its task, less its barrier waits
  std::vector<double> waited;  // per thread: at barriers
};

class ThreadTeam {
 public:
  explicit ThreadTeam(int threads, bool timed = false);
  ~ThreadTeam();
  ThreadTeam(const ThreadTeam&) = delete;
  ThreadTeam& operator=(const ThreadTeam&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }
  bool timed() const { return timed_; }
  const std::map<std::string, PhaseTimes>& phase_times() const { return times_; }
  static double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
  /// Called by every thread t of a running task: returns once all have called it.
  void barrier(int t);

  template <class Task>
  void run(const char* phase, Task&& task) {
    if (!timed_) return run_untimed(task);
    PhaseTimes& times = times_[phase];
    times.busy.resize(static_cast<std::size_t>(size()));
    times.waited.resize(static_cast<std::size_t>(size()));
    const double start = now();
    run_untimed([&](int t) {
      const auto k = static_cast<std::size_t>(t);  // one element per thread
      const double begin = now(), waited = waited_[k];
      task(t);
      times.busy[k] += now() - begin - (waited_[k] - waited);
      times.waited[k] += waited_[k] - waited;
    });
    times.wall += now() - start;
    ++times.runs;
  }

 private:
  template <class Task>
  void run_untimed(Task&& task) {
    if (workers_.empty()) {
      task(0);
      return;
    }
    context_ = &task;
    invoke_ = [](void* context, int t) { (*static_cast<std::remove_reference_t<Task>*>(context))(t); };
    start_phase();
    task(0);
    finish_phase();
  }
  void start_phase();
  void finish_phase();
  void work(int t);

  std::vector<std::thread> workers_;
  void* context_ = nullptr;
  void (*invoke_)(void*, int) = nullptr;
  std::atomic<std::uint64_t> generation_{0};  // bumped to start a phase
  std::atomic<int> pending_{0};               // workers still running the current phase
  std::atomic<bool> stop_{false};
  std::atomic<int> arrived_{0};                // threads at the current barrier
  std::atomic<std::uint64_t> barrier_round_{0};  // bumped by the last to arrive
  bool timed_;
  std::vector<double> waited_;  // per thread, when timed: seconds at barriers
  std::map<std::string, PhaseTimes> times_;
};

}  // namespace kinescape::dsmc
