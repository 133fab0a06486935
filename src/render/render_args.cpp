// The command line of `ibdem render` (interface.md), shared by ibdem and
// ibdem-render-egl.
#include <cstdlib>

#include "ibdem/render/render_run.hpp"
#include "ibdem/util/error.hpp"

namespace ibdem::render {

const char* const kRenderHelp = R"(render options:
  --frame N       render frame N of DIR/series.pvd (default: the last)
  --all           render every frame
  --width W --height H   image size in pixels (default: 1280 x 720)
  --backend osmesa|egl   headless OpenGL: OSMesa (default) or EGL surfaceless (ibdem-render-egl)
  --color-by band|material|speed      particle colours (default: [render] color_by)
  --field void_fraction|pressure|speed|none   gas field (default: [render] field)
  --arrows N      gas velocity arrows averaged over N x N cells, 0 = none (default: [render] arrows)
  --view side|top|end|iso     3-D camera (default: side)
  --section x|y|z[=VALUE]     3-D gas section plane (default: the centre, normal to the view)
  --particles near|all        3-D: particles within a diameter of the section (default) or all
  --movie         render every frame, then DIR/renders/movie.ogv (and movie.mp4 with ffmpeg)
  --fps N         movie frames per second (default: 10)
  writes DIR/renders/frame_NNNNNN.png
)";

namespace {

[[noreturn]] void bad(const std::string& what) { throw InputError("render: " + what + " (see ibdem --help)"); }

long whole(const std::string& opt, const std::string& v, long lo, long hi) {
  char* end = nullptr;
  const long x = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || x < lo || x > hi)
    bad(opt + " " + v + ": expected a whole number from " + std::to_string(lo) + " to " + std::to_string(hi));
  return x;
}

}  // namespace

RenderOptions parse_render_args(const std::vector<std::string>& a) {
  RenderOptions o;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string& opt = a[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= a.size()) bad(opt + " needs a value");
      return a[++i];
    };
    if (opt == "--frame") o.frame = whole(opt, value(), 0, 1L << 40);
    else if (opt == "--all") o.all = true;
    else if (opt == "--width") o.width = static_cast<int>(whole(opt, value(), 16, 8192));
    else if (opt == "--height") o.height = static_cast<int>(whole(opt, value(), 16, 8192));
    else if (opt == "--backend") o.backend = value();
    else if (opt == "--color-by") o.style.color_by = value();
    else if (opt == "--field") o.style.field = value();
    else if (opt == "--arrows") o.style.arrows = static_cast<int>(whole(opt, value(), 0, 1000));
    else if (opt == "--view") o.style.view = value();
    else if (opt == "--section") o.style.section = value();
    else if (opt == "--particles") o.style.particles = value();
    else if (opt == "--movie") o.movie = true;
    else if (opt == "--fps") o.fps = static_cast<int>(whole(opt, value(), 1, 120));
    else if (!opt.empty() && opt[0] == '-') bad("unknown option " + opt);
    else if (o.dir.empty()) o.dir = opt;
    else bad("more than one run folder given (" + o.dir + ", " + opt + ")");
  }
  if (o.dir.empty()) bad("no run folder given");
  if (o.all && o.frame) bad("give --frame N or --all, not both");
  if (o.movie && o.frame) bad("--movie renders every frame; give --movie alone (or with --all), not with --frame");
  if (o.movie) o.all = true;
  if (o.backend != "osmesa" && o.backend != "egl") bad("--backend " + o.backend + ": expected osmesa or egl");
  return o;
}

}  // namespace ibdem::render
