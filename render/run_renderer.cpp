// The pipeline behind `slosh render` and the end of `slosh run`. Snapshots are read one at a time
// so memory stays at one state whatever the run's length.
#include "run_renderer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <future>
#include <stdexcept>

#include "chart.h"
#include "image.h"
#include "snapshot.h"
#include "video.h"

namespace slosh::render {
namespace fs = std::filesystem;

namespace {

void plot(Canvas& canvas, Chart chart, const std::string& heading, const std::string& path) {
  const float s = canvas.height() / 600.f;
  canvas.begin(Color{1, 1, 1});
  canvas.text(20 * s, 36 * s, heading, 26 * s, Color{0.08f, 0.08f, 0.08f});
  draw_chart(canvas, chart, {16 * s, 56 * s, canvas.width() - 16 * s, canvas.height() - 10 * s}, 20 * s);
  write_png(path, canvas.finish());
}

}  // namespace

std::vector<std::string> write_probe_plots(const ProbeTable& probes, const std::string& plots_dir,
                                           const std::string& scene_name, int width, int height,
                                           const std::string& font_path) {
  std::vector<std::string> written;
  const std::vector<double>* t = probes.column("t");
  if (!t || t->empty()) return written;
  fs::create_directories(plots_dir);
  Canvas canvas(width, height, font_path);
  Chart base;
  base.x_min = *std::min_element(t->begin(), t->end());
  base.x_max = std::max(*std::max_element(t->begin(), t->end()), base.x_min + 1e-9);
  const Color blue{0.05f, 0.35f, 0.65f}, orange{0.80f, 0.35f, 0.05f}, green{0.10f, 0.55f, 0.25f};
  if (probes.has_values("tip_dx") || probes.has_values("tip_dy")) {
    Chart c = base;
    c.title = "baffle tip displacement";
    c.y_label = "mm";
    c.series = {{"tip_dx", t, probes.column("tip_dx"), 1000.0, orange},
                {"tip_dy", t, probes.column("tip_dy"), 1000.0, blue}};
    plot(canvas, c, scene_name + ": baffle tip", plots_dir + "/tip.png");
    written.push_back(plots_dir + "/tip.png");
  }
  if (probes.has_values("wave_right") || probes.has_values("wave_left")) {
    Chart c = base;
    c.title = "free-surface elevation at the walls";
    c.y_label = "mm";
    c.series = {{"wave_right", t, probes.column("wave_right"), 1000.0, blue},
                {"wave_left", t, probes.column("wave_left"), 1000.0, green}};
    plot(canvas, c, scene_name + ": wave height", plots_dir + "/wave.png");
    written.push_back(plots_dir + "/wave.png");
  }
  if (probes.has_values("p_right")) {
    Chart c = base;
    c.title = "right-wall pressure sensor p_right";
    c.y_label = "Pa";
    c.series = {{"p_right", t, probes.column("p_right"), 1.0, blue}};
    plot(canvas, c, scene_name + ": wall pressure", plots_dir + "/pressure.png");
    written.push_back(plots_dir + "/pressure.png");
  }
  if (probes.has_values("front_x")) {
    Chart c = base;
    c.title = "dam-break front position front_x";
    c.y_label = "mm";
    c.series = {{"front_x", t, probes.column("front_x"), 1000.0, blue}};
    plot(canvas, c, scene_name + ": surge front", plots_dir + "/front.png");
    written.push_back(plots_dir + "/front.png");
  }
  return written;
}

RunRenderResult render_run_directory(const std::string& run_dir, RenderSettings settings,
                                     const RunRenderOptions& options) {
  RunRenderResult result;
  const auto fail = [&](int code, std::string message) {
    result.code = code;
    result.message = std::move(message);
    return result;
  };
  std::error_code ec;
  if (!fs::is_directory(run_dir, ec)) return fail(2, "run directory not found: " + run_dir);
  const fs::path dir(run_dir);
  const fs::path pvd = dir / "snapshots" / "particles.pvd";
  if (!fs::is_regular_file(pvd, ec)) return fail(2, "snapshot series not found: " + pvd.string());
  std::vector<std::pair<double, std::string>> entries;
  try {
    entries = read_pvd(pvd.string());
  } catch (const std::exception& e) {
    return fail(2, "cannot read " + pvd.string() + ": " + e.what());
  }
  if (entries.empty()) return fail(2, "no snapshots listed in " + pvd.string());

  ProbeTable probes;
  bool have_probes = false;
  const fs::path csv = dir / "probes.csv";
  try {
    if (fs::is_regular_file(csv, ec)) {
      probes = read_probe_csv(csv.string());
      have_probes = probes.column("t") != nullptr;
    } else {
      result.warnings.push_back("no " + csv.string() + ": frames without the probe strip, no plots");
    }
  } catch (const std::exception& e) {
    result.warnings.push_back(std::string(e.what()) + ": frames without the probe strip");
  }
  if (settings.max_roll_deg == 0 && have_probes)
    if (const std::vector<double>* roll = probes.column("roll_deg"))
      for (double r : *roll)
        if (std::isfinite(r)) settings.max_roll_deg = std::max(settings.max_roll_deg, std::abs(r));

  const fs::path frames = dir / "frames";
  fs::create_directories(frames, ec);
  if (ec) return fail(2, "cannot create " + frames.string() + ": " + ec.message());
  // stale frames of an earlier, longer render would end up in the video
  for (const auto& f : fs::directory_iterator(frames, ec))
    if (f.path().filename().string().rfind("frame_", 0) == 0 && f.path().extension() == ".png")
      fs::remove(f.path(), ec);

  try {
    FrameRenderer renderer(settings);
    // PNG encoding costs about as much as drawing: frame i is written on a second thread while
    // frame i + 1 is drawn (declared in this order so the writer finishes before `written` goes)
    Image written;
    std::future<void> writing;
    const int total = static_cast<int>(entries.size());
    for (int i = 0; i < total; ++i) {
      const fs::path vtp = pvd.parent_path() / entries[static_cast<std::size_t>(i)].second;
      Snapshot snap;
      try {
        snap = read_vtp(vtp.string());
      } catch (const std::exception& e) {
        return fail(2, "cannot read snapshot " + vtp.string() + ": " + e.what());
      }
      char name[32];
      std::snprintf(name, sizeof name, "frame_%06d.png", i);
      const Image& image = renderer.render(snap, have_probes ? &probes : nullptr);
      if (writing.valid()) writing.get();  // rethrows a failed write
      written = image;
      writing = std::async(std::launch::async, [&written, path = (frames / name).string()] {
        write_png(path, written);
      });
      result.frames = i;  // frames finished writing
      if (options.progress) options.progress(i + 1, total);
    }
    if (writing.valid()) writing.get();
    result.frames = total;
    if (options.plots && have_probes)
      write_probe_plots(probes, (dir / "plots").string(), settings.scene_name, 1200, 600, settings.font_path);
  } catch (const std::exception& e) {
    return fail(2, e.what());
  }

  if (options.video) {
    const VideoResult v = encode_video(run_dir, settings.fps, options.ffmpeg);
    if (v.status != VideoResult::Status::Ok) return fail(4, v.message);
  }
  return result;
}

}  // namespace slosh::render
