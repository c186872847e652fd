// The slosh command: `slosh run SCENE.json ...` simulates and writes a run directory,
// `slosh render RUN_DIR ...` turns a run directory into frames and a video.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "app/batch_cli.h"
#include "app/preview.h"
#include "app/run_driver.h"
#include "app/scene_loader.h"
#include "app/thread_policy.h"

#if __has_include(<omp.h>)
#include <omp.h>
#define SLOSH_HAVE_OMP 1
#endif

#if defined(SLOSH_WITH_RENDER) && __has_include("render_command.h")
#include "app/render_command.h"
#define SLOSH_HAVE_RENDER 1
#endif

namespace {

constexpr const char* kNoRenderer =
    "slosh was built without the renderer (SLOSH_WITH_RENDER off or render/ missing): no frames "
    "or video. Install libosmesa6-dev libglm-dev libstb-dev ffmpeg and rebuild.";

#ifdef SLOSH_HAVE_RENDER
int render(const std::string& run_dir, const std::string& field, const std::string& frame,
           slosh::RenderRequest request = {}) {
  if (!field.empty()) request.field = field;
  if (!frame.empty()) request.frame = frame;
  return slosh::render_run(run_dir, request);
}
#endif

// The command line's words: a first word that is not an option must name a subcommand.
bool unknown_command(int argc, char** argv, const CLI::App& app, std::string& word) {
  if (argc < 2 || argv[1][0] == '-') return false;
  word = argv[1];
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    if (sub->check_name(word)) return false;
  return true;
}

int slosh_main(int argc, char** argv) {
  slosh::app::wait_briefly(argv);  // before anything else: it may restart the program
  CLI::App app{
      "slosh: 2D MPS-FSI sloshing simulator (Yang et al. 2018) for a rolling tank with an "
      "elastic baffle, with a headless renderer."};
  app.require_subcommand(1);
  app.set_version_flag("--version", SLOSH_VERSION);

  CLI::App* run = app.add_subcommand("run",
                                     "simulate a scene; writes run.json, probes.csv, "
                                     "snapshots/ and (unless --no-render) frames/ and "
                                     "video.mp4");
  std::string scene_file, out_dir;
  std::vector<std::string> sets;
  bool no_render = false, resume = false;
  int threads = 0;
  double checkpoint_min = 10;
  run->add_option("scene", scene_file, "scene file (JSON; keys in scenes/README.md)")
      ->required()
      ->type_name("SCENE.json");
  run->add_option("--out,-o", out_dir, "run directory (default: out/<scene name>)")
      ->type_name("DIR");
  run->add_option("--set", sets,
                  "override a scene value by its dotted path, SI units: --set time.end=2 (s), "
                  "--set solids.0.youngs_modulus=5e5 (Pa), --set solids=[], "
                  "--set tank.motion=null; the value is JSON where it parses, else a string; "
                  "repeatable")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  run->add_flag("--no-render", no_render, "skip frames and video (snapshots are still written)");
  run->add_option("--threads,-j", threads,
                  "OpenMP threads (default: OMP_NUM_THREADS if set, else the cores that are free "
                  "at the start, at least 1); the threads spin briefly at barriers, then sleep "
                  "(GOMP_SPINCOUNT=1000) unless OMP_WAIT_POLICY or GOMP_SPINCOUNT is set")
      ->check(CLI::Range(1, 1024))
      ->type_name("N");
  run->add_option("--checkpoint-every", checkpoint_min,
                  "minutes of wall time between checkpoints (DIR/checkpoint.bin; the end state is "
                  "saved too; 0: none)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber)
      ->type_name("MIN");
  bool preview = false;
  run->add_flag(
      "--preview", preview,
      "a quick look: the scene coarser (resolution.l0 doubled, or x1.75, x1.5, x1.25 where "
      "a solid needs it; time.dt_max with it; solids three particles across) and 640 px frames, "
      "into out/<scene name>-preview by default; run.json \"preview\" lists the changes");
  run->add_flag("--resume", resume,
                "continue the run in DIR from its checkpoint, as if it had not stopped (the same "
                "scene and --set values; a later time.end extends a finished run)");

  CLI::App* rend = app.add_subcommand("render", "draw the frames and video.mp4 of a run directory");
  std::string run_dir, field, frame;
  rend->add_option("run_dir", run_dir, "run directory written by `slosh run`")
      ->required()
      ->type_name("RUN_DIR");
  rend->add_option("--field", field,
                   "colour by: pressure (Pa), stress (solid von Mises, Pa) or speed (m/s); "
                   "default: the scene's render.field")
      ->check(CLI::IsMember({"pressure", "stress", "speed"}))
      ->type_name("F");
  rend->add_option("--frame", frame,
                   "lab: the tank rolls on screen; tank: drawn in the tank frame; default: the "
                   "scene's render.frame")
      ->check(CLI::IsMember({"lab", "tank"}))
      ->type_name("FRAME");

  bool gif = false;
  int gif_width = 640;
  double gif_fps = 15;
  rend->add_flag(
      "--gif", gif,
      "also write video.gif for slides (ffmpeg, one palette for the animation, looping)");
  rend->add_option("--gif-width", gif_width,
                   "width of video.gif in pixels (narrower frames keep theirs)")
      ->capture_default_str()
      ->check(CLI::Range(16, 16384))
      ->type_name("PX");
  rend->add_option(
          "--gif-fps", gif_fps,
          "frames per second of video.gif at most: every k-th frame, k = round(render.fps / "
          "this)")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 100.0))
      ->type_name("F");

  CLI::App* schema = app.add_subcommand("schema", "print every scene key as a Markdown table");
  schema->group("");  // a maintenance tool for scenes/README.md, kept out of the help
  const slosh::app::BatchCommands batch(app);  // slosh compare, slosh sweep

  std::string word;
  if (unknown_command(argc, argv, app, word)) {
    std::string known;
    for (const CLI::App* sub :
         app.get_subcommands([](const CLI::App* c) { return !c->get_group().empty(); }))
      known += sub->get_name() + ", ";
    std::cerr << "slosh: unknown command \"" << word << "\" (expected one of " << known
              << "or --help)\n";
    return slosh::app::kExitBadInput;
  }
  try {
    app.parse(argc, argv);
    if (!std::isfinite(checkpoint_min))
      throw CLI::ValidationError("--checkpoint-every", "expected a finite number of minutes, got " +
                                                           std::to_string(checkpoint_min));
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : slosh::app::kExitBadInput;
  }

  if (batch.selected()) return batch.run(argc, argv);
  if (*schema) {
    std::cout << slosh::app::schema_markdown();
    return 0;
  }

  if (*rend) {
#ifdef SLOSH_HAVE_RENDER
    slosh::RenderRequest request;
    request.gif = gif;
    request.gif_width = gif_width;
    request.gif_fps = gif_fps;
    return render(run_dir, field, frame, request);
#else
    std::cerr << "slosh: " << kNoRenderer << '\n';
    return 1;
#endif
  }

  slosh::app::LoadedScene scene;
  slosh::app::PreviewPlan preview_plan;
  try {
    scene = slosh::app::load_scene(scene_file, sets);
    if (preview) {
      preview_plan = slosh::app::plan_preview(scene);
      std::vector<std::string> all = sets;
      all.insert(all.end(), preview_plan.sets.begin(), preview_plan.sets.end());
      scene = slosh::app::load_scene(scene_file, all);
      if (out_dir.empty()) out_dir = slosh::app::default_preview_dir(scene);
      std::cerr << "slosh: preview:";
      for (const std::string& set : preview_plan.sets) std::cerr << " " << set;
      if (preview_plan.sets.empty()) std::cerr << " nothing to coarsen";
      std::cerr << '\n';
    }
  } catch (const slosh::app::SceneError& e) {
    std::cerr << "slosh: " << e.what() << '\n';
    return slosh::app::kExitBadInput;
  }

#ifdef SLOSH_HAVE_OMP
  if (threads == 0) threads = slosh::app::default_threads();
  if (threads > 0) omp_set_num_threads(threads);
#endif

  slosh::app::RunOptions options;
  options.out_dir = out_dir;
  options.threads = threads;
  options.command_line.assign(argv, argv + argc);
  options.sets = sets;
  options.progress_tty = isatty(STDERR_FILENO) != 0;
  options.checkpoint_every_s = 60 * checkpoint_min;
  options.resume = resume;
  if (preview) options.preview = preview_plan.record;
  if (!no_render) {
#ifdef SLOSH_HAVE_RENDER
    // the frames are drawn on a thread beside the simulation's; llvmpipe's rasterizer threads get
    // the cores neither takes (none on two cores with two simulation threads: the render thread
    // rasterizes itself) unless LP_NUM_THREADS says otherwise (read by the first OSMesa context)
    long sim_threads = std::max(threads, 1);
#ifdef SLOSH_HAVE_OMP
    if (threads <= 0) sim_threads = omp_get_max_threads();  // OMP_NUM_THREADS's
#endif
    const long cores = sysconf(_SC_NPROCESSORS_ONLN);
    setenv("LP_NUM_THREADS", std::to_string(std::max(0L, cores - sim_threads - 1)).c_str(), 0);
    options.frames = std::make_shared<slosh::RunFrames>(8, options.live_every_s);
#else
    std::cerr << "slosh: " << kNoRenderer << " Writing the snapshots only.\n";
#endif
  }
  return slosh::app::run_scene(scene, options, std::cerr);
}

}  // namespace

// Every exception ends here with a message and an exit status, never in std::terminate: bad
// input (a scene, a JSON value) is status 2, anything else the run could not survive status 3.
int main(int argc, char** argv) {
  // a file size limit (ulimit -f) makes writes fail with EFBIG, reported, instead of killing slosh
  std::signal(SIGXFSZ, SIG_IGN);
  try {
    return slosh_main(argc, argv);
  } catch (const slosh::app::SceneError& e) {
    std::cerr << "slosh: " << e.what() << '\n';
    return slosh::app::kExitBadInput;
  } catch (const nlohmann::json::exception& e) {
    std::cerr << "slosh: invalid input: " << e.what() << '\n';
    return slosh::app::kExitBadInput;
  } catch (const std::bad_alloc&) {
    std::cerr << "slosh: out of memory (a finer resolution.l0 than the machine holds?)\n";
    return slosh::app::kExitSimulationFailed;
  } catch (const std::exception& e) {
    std::cerr << "slosh: " << e.what() << '\n';
    return slosh::app::kExitSimulationFailed;
  } catch (...) {
    std::cerr << "slosh: stopped by an unknown error\n";
    return slosh::app::kExitSimulationFailed;
  }
}
