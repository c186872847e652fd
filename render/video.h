// H.264 video and an animated GIF from numbered PNG frames through the ffmpeg command line,
// started without a shell.
#pragma once

#include <string>

namespace slosh::render {

struct VideoResult {
  enum class Status { Ok, NotFound, Failed } status = Status::Ok;
  int exit_code = 0;    // ffmpeg's exit status when Failed (-1: killed by a signal)
  std::string message;  // for the user, empty when Ok
};

// Encodes run_dir/frames/frame_%06d.png into run_dir/video.mp4 (libx264, yuv420p, even size,
// +faststart) at fps; ffmpeg's output goes to run_dir/ffmpeg.log. ffmpeg runs with run_dir as its
// working directory, so the run directory's name never appears in its arguments: spaces, quotes,
// '%' or "$(...)" in it are harmless. `ffmpeg` is the program looked up in PATH.
VideoResult encode_video(const std::string& run_dir, int fps, const std::string& ffmpeg = "ffmpeg");

// An animated GIF for slides, beside the video: ffmpeg's two-pass palette (palettegen, paletteuse).
struct GifOptions {
  int width = 640;  // pixels; frames narrower than this keep their width
  double fps = 15;  // frames per second at most: every k-th frame, k = round(video fps / fps)
};
// Every k-th frame (gif_frame_step) of run_dir/frames into run_dir/video.gif at fps / k frames per
// second (GIF delays are whole centiseconds), looping; started like encode_video.
VideoResult encode_gif(const std::string& run_dir, int fps, const GifOptions& gif,
                       const std::string& ffmpeg = "ffmpeg");
int gif_frame_step(int fps, double gif_fps);

// Creates dir/frames and removes the frame_*.png in it (stale frames of an earlier, longer render
// would end up in the video). Returns an error message, empty on success.
std::string prepare_frames_dir(const std::string& dir);

}  // namespace slosh::render
