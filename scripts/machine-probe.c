/* What two cores of this machine give together, as a yardstick for the engine's 1 -> 2 thread speed-up
 * (`make bench` runs it before the DSMC cases). `machine-probe cpu` times independent square-root chains (no
 * memory traffic); `machine-probe memory` streams a 256 MB array read-modify-write, far beyond the caches. The
 * bench runs each alone and as two simultaneous processes: a ratio 2 * t_alone / t_pair near 2 means the cores
 * do not share that resource; a memory ratio near 1 means their memory bandwidth is shared, and a phase of the
 * engine bound by it cannot speed up with a second thread.
 * Prints the seconds taken. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char** argv) {
  if (argc != 2 || (strcmp(argv[1], "cpu") != 0 && strcmp(argv[1], "memory") != 0)) {
    fprintf(stderr, "usage: machine-probe cpu|memory\n");
    return 2;
  }
  double check = 0;
  const double start = now();
  if (strcmp(argv[1], "cpu") == 0) {
    double x[4] = {1.1, 1.2, 1.3, 1.4};
    for (long i = 0; i < 200000000L; ++i)
      for (int k = 0; k < 4; ++k) x[k] = sqrt(x[k] * 1.0000001 + 0.5);
    check = x[0] + x[1] + x[2] + x[3];
  } else {
    const size_t n = (size_t)1 << 25; /* doubles: 256 MB */
    double* v = malloc(n * sizeof *v);
    if (!v) return 1;
    for (size_t i = 0; i < n; ++i) v[i] = (double)i;
    for (int pass = 0; pass < 20; ++pass)
      for (size_t i = 0; i < n; ++i) v[i] = v[i] * 1.0000001 + 1.0;
    check = v[n / 2];
    free(v);
  }
  /* The result is printed to stderr so the loops cannot be optimised away. */
  fprintf(stderr, "(%g)\n", check);
  printf("%.3f\n", now() - start);
  return 0;
}
