// The command lines of `slosh compare` and `slosh sweep` (docs/DESIGN.md section 4), registered on
// the slosh CLI by main.cpp.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace slosh::app {

struct CompareArgs {
  std::vector<std::string> scenes;
  std::string out_dir;  // default out/compare
  std::vector<std::string> sets;
  int jobs = 1;
  bool no_render = false;  // the runs' own frames and videos
  bool no_video = false;   // the comparison's grid video
};

struct SweepArgs {
  std::string scene;
  std::vector<std::string> vary;  // KEY=v1,v2,...
  std::string out_dir;            // default out/sweep_<scene name>
  std::vector<std::string> sets;
  int jobs = 1;
  bool no_render = false, no_video = false;
  std::string emit;     // write the runs' commands here and run nothing
  bool gather = false;  // run nothing: gather the finished runs into the summary
};

// Runs the command; returns the exit status. command_line: argv as given, for the summary.
int compare_command(const CompareArgs& args, const std::vector<std::string>& command_line);
int sweep_command(const SweepArgs& args, const std::vector<std::string>& command_line);

// Adds both subcommands to app; run() runs the one that was parsed.
class BatchCommands {
 public:
  explicit BatchCommands(CLI::App& app);
  bool selected() const;
  int run(int argc, char** argv) const;

 private:
  CLI::App* compare_ = nullptr;
  CLI::App* sweep_ = nullptr;
  CompareArgs compare_args_;
  SweepArgs sweep_args_;
};

}  // namespace slosh::app
