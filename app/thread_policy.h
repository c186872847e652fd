// How the slosh command uses the cores of a shared machine. OpenMP's threads (libgomp) spin for a
// while at each barrier before they sleep; when the cores are busy with other work, a spinning
// thread keeps its partner (descheduled) from running, and a two-thread run can take several times
// longer than a one-thread run. So slosh makes the threads wait passively, and takes only the
// cores that the load average leaves free, unless told otherwise.
#pragma once

namespace slosh::app {

// Restarts the program (same arguments) with OMP_WAIT_POLICY=passive in its environment when
// neither OMP_WAIT_POLICY nor GOMP_SPINCOUNT is set: libgomp reads them once, when it is loaded,
// before main runs. Call first thing in main. Returns if nothing was to be done or the restart
// failed (then the run goes on with the runtime's own policy).
void wait_passively(char** argv);

// Threads for a run without --threads: the value of OMP_NUM_THREADS if set (0: the user's), else
// the cores less the 1-minute load average, rounded, at least 1.
int threads_for_free_cores(int cores, double load_average);
int default_threads();  // the above for this machine; 0 when OMP_NUM_THREADS is set

}  // namespace slosh::app
