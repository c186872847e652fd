// The command line shared by the benchmark drivers that take only --repeat N and --no-write:
// a mistyped option stops with status 2 before anything is measured or BENCHMARKS.md rewritten.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>

namespace slosh::bench {

struct RepeatOptions {
  const char* program;  // in messages
  const char* what;     // what is repeated, e.g. "solves"
  const char* section;  // BENCHMARKS.md section the driver writes
  int repeat;           // the default, then what the command line says
  bool write = true;
};

inline std::string repeat_usage(const RepeatOptions& o) {
  return std::string("usage: ") + o.program + " [--repeat N] [--no-write]\n  --repeat N   " +
         o.what + " per configuration, the fastest kept (default " + std::to_string(o.repeat) +
         ")\n  --no-write   print the rows only; otherwise they also replace BENCHMARKS.md's " +
         o.section + " section\n";
}

// Reads argv into `o`; returns the exit status when the driver should stop now (0 after --help,
// 2 on bad input), nothing when it should run.
inline std::optional<int> parse_repeat_options(int argc, char** argv, RepeatOptions& o) {
  const std::string usage = repeat_usage(o);
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--help") || !std::strcmp(argv[a], "-h")) {
      std::fputs(usage.c_str(), stdout);
      return 0;
    } else if (!std::strcmp(argv[a], "--repeat")) {
      if (a + 1 >= argc) {
        std::fprintf(stderr, "%s: --repeat needs a value\n%s", o.program, usage.c_str());
        return 2;
      }
      o.repeat = std::atoi(argv[++a]);
      if (o.repeat < 1) {
        std::fprintf(stderr, "%s: --repeat takes a whole number >= 1, not '%s'\n%s", o.program,
                     argv[a], usage.c_str());
        return 2;
      }
    } else if (!std::strcmp(argv[a], "--no-write")) {
      o.write = false;
    } else {
      std::fprintf(stderr, "%s: unknown argument '%s'\n%s", o.program, argv[a], usage.c_str());
      return 2;
    }
  }
  return std::nullopt;
}

}  // namespace slosh::bench
