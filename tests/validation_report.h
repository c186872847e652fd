// One figure of VALIDATION.md's summary table, from the test that measures it: printed, and
// appended to the file named by SLOSH_VALIDATION_REPORT when set (scripts/validation-summary.sh
// collects the lines into the table). case_no is the case of ../shared/VALIDATION.md; a case
// measured by several tests gets one line from each, joined in the table.
#pragma once

#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace slosh {

inline void report_case(int case_no, bool holds, const char* format, ...) {
  char text[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(text, sizeof text, format, args);
  va_end(args);
  std::printf("[validation %d] %s: %s\n", case_no, holds ? "holds" : "fails", text);
  if (const char* path = std::getenv("SLOSH_VALIDATION_REPORT")) {
    if (std::FILE* f = std::fopen(path, "a")) {
      std::fprintf(f, "%d\t%s\t%s\n", case_no, holds ? "yes" : "no", text);
      std::fclose(f);
    }
  }
}

}  // namespace slosh
