#pragma once
// `ibdem render DIR`: frames of a run (DIR/series.pvd and frames/) as PNG
// images in DIR/renders/, and movies of them (docs/rendering.md).
#include <cstddef>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "ibdem/render/frame_style.hpp"

namespace ibdem::render {

struct RenderOptions {
  std::string dir;                    // a run folder with series.pvd
  std::optional<std::size_t> frame;   // frame index; default: the last (every frame with --movie)
  bool all = false;                   // every frame
  int width = 1280, height = 720;
  std::string backend = "osmesa";     // "osmesa" | "egl"
  StyleOverrides style;               // --color-by, --field, --arrows, --view, --section, --particles
  bool movie = false;                 // DIR/renders/movie.ogv (and movie.mp4 with ffmpeg)
  int fps = 10;
};

// The options of `ibdem render` (its arguments after "render"); bad ones:
// InputError naming the option and what is allowed.
RenderOptions parse_render_args(const std::vector<std::string>& args);
// The render options' help text (for ibdem --help).
extern const char* const kRenderHelp;

struct RenderedFrame {
  std::size_t index;
  double time;
  std::string png;
  double seconds;  // wall time to read, render and write this frame
};

// One output time of series.pvd: the files of its parts (empty: absent).
struct SeriesFrame {
  double time = 0;
  std::string particles, gas, bodies;  // paths relative to the run folder
};

// The frames listed in DIR/series.pvd, in time order; throws InputError if
// the folder or the series is missing or lists no frame.
std::vector<SeriesFrame> read_series(const std::string& dir);

// Renders the frames asked for (and the movie); progress lines go to `log`
// if given. Bad options or input: InputError; OpenGL or I/O: RunError.
// Runs in this process: o.backend must be the one this binary is built
// with (offscreen_context.hpp).
std::vector<RenderedFrame> render_run(const RenderOptions& o, std::ostream* log);

// `ibdem render ARGS` (the arguments after "render"): parses them,
// renders here or hands --backend egl to ibdem-render-egl; the exit code.
// Bad input: InputError; failures: RunError.
int render_command(const std::vector<std::string>& args);

// "frame_NNNNNN.png", the PNG of frame `index` in DIR/renders.
std::string frame_png_name(std::size_t index);

// `ibdem render --backend egl`: runs ibdem-render-egl (beside this
// executable) with the same arguments; its exit code. InputError if it is not there.
int run_egl_helper(const std::vector<std::string>& args);

}  // namespace ibdem::render
