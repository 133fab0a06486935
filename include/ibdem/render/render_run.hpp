#pragma once
// `ibdem render DIR`: frames of a run (DIR/series.pvd and frames/) as PNG
// images in DIR/renders/ (docs/rendering.md).
#include <cstddef>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace ibdem::render {

struct RenderOptions {
  std::string dir;                    // a run folder with series.pvd
  std::optional<std::size_t> frame;   // frame index; default: the last
  bool all = false;                   // every frame
  int width = 1280, height = 720;
  std::string backend = "osmesa";     // "osmesa" ("egl": not in this version)
};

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

// Renders the frames asked for; progress lines go to `log` if given.
// Bad options or input: InputError; OpenGL or I/O failures: RunError.
std::vector<RenderedFrame> render_run(const RenderOptions& o, std::ostream* log);

}  // namespace ibdem::render
