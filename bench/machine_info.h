// What a benchmark row records about how it was made: the command line, the CPU model and the
// 1-min load average (other jobs on a shared machine skew the figures).
#pragma once

#include <fstream>
#include <string>

namespace slosh::bench {

inline std::string command_line(const std::string& program, int argc, char** argv) {
  std::string command = program;
  for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
  return command;
}

inline std::string cpu_model() {
  if (std::ifstream cpu("/proc/cpuinfo"); cpu)
    for (std::string l; std::getline(cpu, l);)
      if (l.rfind("model name", 0) == 0) return l.substr(l.find(':') + 2);
  return "unknown";
}

inline std::string load_average() {
  std::string load = "?";
  if (std::ifstream la("/proc/loadavg"); la) la >> load;
  return load;
}

}  // namespace slosh::bench
