#include "app/thread_policy.h"

#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

namespace slosh::app {
namespace {

// the machine's CPU time so far (USER_HZ ticks): all of it, and that spent idle
bool cpu_ticks(double& total, double& idle) {
  std::ifstream in("/proc/stat");
  std::string line;
  if (!in || !std::getline(in, line) || line.rfind("cpu ", 0) != 0) return false;
  std::istringstream fields(line.substr(4));
  total = idle = 0;
  double v = 0;
  for (int k = 0; fields >> v; ++k) {
    if (k >= 8) break;  // guest time is counted in user time already
    total += v;
    if (k == 3 || k == 4) idle += v;  // idle, iowait
  }
  return total > 0;
}

}  // namespace

void wait_briefly(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") || std::getenv("GOMP_SPINCOUNT")) return;
  if (setenv("GOMP_SPINCOUNT", std::to_string(kSpinCount).c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv);  // returns only on failure
}

int threads_for_free_cores(int cores, double busy_cores) {
  const double free_cores = cores - std::max(0.0, busy_cores);
  return std::clamp(static_cast<int>(std::lround(free_cores)), 1, std::max(1, cores));
}

double busy_cores_now() {
  double total0 = 0, idle0 = 0, total1 = 0, idle1 = 0;
  const unsigned online = std::max(1u, std::thread::hardware_concurrency());
  if (cpu_ticks(total0, idle0)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (cpu_ticks(total1, idle1) && total1 > total0)
      return online * (1 - (idle1 - idle0) / (total1 - total0));
  }
  double load = 0;
  if (getloadavg(&load, 1) != 1) load = 0;
  return load;
}

int default_threads() {
  if (std::getenv("OMP_NUM_THREADS")) return 0;
  cpu_set_t mine;  // the cores this process may use (taskset), else all of them
  const int cores = sched_getaffinity(0, sizeof mine, &mine) == 0
                        ? CPU_COUNT(&mine)
                        : static_cast<int>(std::thread::hardware_concurrency());
  // busy cores beyond those this process may not use do not take its own
  const int outside = static_cast<int>(std::thread::hardware_concurrency()) - cores;
  return threads_for_free_cores(cores, busy_cores_now() - std::max(0, outside));
}

}  // namespace slosh::app
