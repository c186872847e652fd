// index.html in a run, compare or sweep directory: a static page (no server, no network, no
// script) with the video, the plots, the scene's parameters, the summary figures and links to the
// raw files, all by relative paths so the directory can be moved or served as it is.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace slosh::app {

// DIR/index.html from DIR/run.json and the files beside it. Returns false (and writes nothing)
// when run.json cannot be read; never throws. While the run goes (status "running", or "ok" with
// outputs.render "pending") the page reloads itself every 5 s (a meta refresh, still no script)
// and shows the latest frame (DIR/live.png) and the plots so far instead of the video.
bool write_run_page(const std::string& run_dir);

// DIR/index.html of a compare or sweep from its summary document (DIR/<kind>.json).
bool write_batch_page(const std::string& out_dir, const nlohmann::json& summary);

// Text with & < > " escaped for HTML.
std::string html_escape(const std::string& s);

}  // namespace slosh::app
