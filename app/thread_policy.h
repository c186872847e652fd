// How the slosh command uses the cores of a shared machine. OpenMP's threads (libgomp) spin for a
// while at each barrier before they sleep. A long spin beside other work keeps a descheduled
// partner from running (a two-thread run can take several times longer than a one-thread run); no
// spin at all (OMP_WAIT_POLICY=passive) costs a sleep and a wake-up, tens of microseconds on a
// virtual machine, at each of the hundreds of parallel loops of a step. So slosh has the threads
// spin briefly, then sleep, and takes only the cores that are free when it starts, unless told
// otherwise.
#pragma once

namespace slosh::app {

// libgomp's spin count before a waiting thread sleeps: about ten microseconds.
constexpr int kSpinCount = 1000;

// Restarts the program (same arguments) with GOMP_SPINCOUNT=kSpinCount in its environment when
// neither OMP_WAIT_POLICY nor GOMP_SPINCOUNT is set: libgomp reads them once, when it is loaded,
// before main runs. Call first thing in main. Returns if nothing was to be done or the restart
// failed (then the run goes on with the runtime's own policy).
void wait_briefly(char** argv);

// Threads for a run without --threads: the cores less those busy, rounded, at least 1.
int threads_for_free_cores(int cores, double busy_cores);
// The cores busy with other work now: /proc/stat over 0.1 s (the 1-minute load average where that
// cannot be read, which still counts a build that has just ended).
double busy_cores_now();
// threads_for_free_cores for this machine and process; 0 when OMP_NUM_THREADS is set (the user's)
int default_threads();

}  // namespace slosh::app
