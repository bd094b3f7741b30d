#pragma once
// A fixed team of threads for the DSMC step's parallel phases (move, sort, collide): run(task) calls
// task(t) for t = 0 .. size()-1, t = 0 on the caller, and returns when all are done.
//
// Why not OpenMP: a step has four short phases (tens of microseconds at a few thousand molecules), and
// libgomp's waiting threads either spin without bound (stalling everything else on a shared 2-core
// machine: measured 40x slower beside two busy processes) or sleep in the kernel, whose wake-up on these
// virtual machines cost ~40 us a phase (measured: 2 threads slower than 1 at lambda0 = 10, Kn0 = 0.01).
// Here a waiting thread spins for a bounded ~50 us, then sleeps on the atomic (a futex): fast hand-offs
// between back-to-back phases, and no more than that wasted per wait when the cores are shared.
#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

namespace kinescape::dsmc {

class ThreadTeam {
 public:
  explicit ThreadTeam(int threads);
  ~ThreadTeam();
  ThreadTeam(const ThreadTeam&) = delete;
  ThreadTeam& operator=(const ThreadTeam&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }

  template <class Task>
  void run(Task&& task) {
    if (workers_.empty()) {
      task(0);
      return;
    }
    context_ = &task;
    invoke_ = [](void* context, int t) { (*static_cast<Task*>(context))(t); };
    start_phase();
    task(0);
    finish_phase();
  }

 private:
  void start_phase();
  void finish_phase();
  void work(int t);

  std::vector<std::thread> workers_;
  void* context_ = nullptr;
  void (*invoke_)(void*, int) = nullptr;
  std::atomic<std::uint64_t> generation_{0};  // bumped to start a phase
  std::atomic<int> pending_{0};               // workers still running the current phase
  std::atomic<bool> stop_{false};
};

}  // namespace kinescape::dsmc
