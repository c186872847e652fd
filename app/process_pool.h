// Runs child processes (argv, no shell), at most N at a time, each with its stdout and stderr
// appended to its own log file: how `slosh compare` and `slosh sweep` run their `slosh run`s.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace slosh::app {

struct ChildJob {
  std::vector<std::string> argv;  // argv[0] is the program's path
  std::string log_path;           // stdout + stderr, appended
};

// Exit statuses, in the order of `jobs` (-1: not started or killed by a signal). `done` is
// called as each job ends with its index and status.
std::vector<int> run_children(const std::vector<ChildJob>& jobs, int parallel,
                              const std::function<void(std::size_t, int)>& done = {});

// The path of the running executable (/proc/self/exe): the `slosh` the children run.
std::string self_executable();

// A shell word: the string in single quotes where it holds anything but [A-Za-z0-9_./=+,:@%-].
std::string shell_quote(const std::string& s);

}  // namespace slosh::app
