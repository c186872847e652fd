// What built this slosh binary: version, git commit (taken when CMake configured the build tree),
// compiler and build type. Recorded in run.json; compare and sweep reuse a finished run only when
// it was made by the same build.
#pragma once

#include <nlohmann/json.hpp>

namespace slosh::app {

// {"version", "commit", "compiler", "build_type"}
nlohmann::json build_info();

}  // namespace slosh::app
