// `ibdem render`: the run's series (series.pvd), the frames asked for
// (frame_renderer.hpp), then the movie (movie.hpp).
#include "ibdem/render/render_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <ostream>
#include <regex>
#include <sstream>

#include "frame_renderer.hpp"
#include "ibdem/render/offscreen_context.hpp"
#include "ibdem/util/error.hpp"
#include "movie.hpp"

namespace ibdem::render {

namespace fs = std::filesystem;

std::vector<SeriesFrame> read_series(const std::string& dir) {
  if (!fs::is_directory(dir)) throw InputError("render: " + dir + ": no such run folder");
  const fs::path pvd = fs::path(dir) / "series.pvd";
  std::ifstream in(pvd);
  if (!in)
    throw InputError("render: " + pvd.string() +
                     ": not found (a run writes it when [output] interval is set; run `ibdem run SCENE.toml --out " +
                     dir + "` first)");
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  const std::regex tag(R"(<DataSet\b([^>]*)/?>)"), attr(R"re((\w+)\s*=\s*"([^"]*)")re");
  std::vector<SeriesFrame> frames;
  std::map<std::string, std::size_t> by_time;  // the time as written: parts of one frame share it
  for (auto it = std::sregex_iterator(s.begin(), s.end(), tag); it != std::sregex_iterator(); ++it) {
    std::map<std::string, std::string> a;
    const std::string body = (*it)[1];
    for (auto jt = std::sregex_iterator(body.begin(), body.end(), attr); jt != std::sregex_iterator(); ++jt)
      a[(*jt)[1]] = (*jt)[2];
    if (!a.count("timestep") || !a.count("file"))
      throw InputError("render: " + pvd.string() + ": a DataSet without timestep or file");
    auto [pos, fresh] = by_time.try_emplace(a["timestep"], frames.size());
    if (fresh) {
      frames.emplace_back();
      frames.back().time = std::strtod(a["timestep"].c_str(), nullptr);
    }
    SeriesFrame& f = frames[pos->second];
    const std::string group = a.count("group") ? a["group"] : "";
    if (group == "gas") f.gas = a["file"];
    else if (group == "bodies") f.bodies = a["file"];
    else f.particles = a["file"];
  }
  if (frames.empty()) throw InputError("render: " + pvd.string() + ": lists no frame");
  std::stable_sort(frames.begin(), frames.end(), [](const auto& x, const auto& y) { return x.time < y.time; });
  return frames;
}

namespace {

// The movies of the rendered frames: movie.ogv always, movie.mp4 with ffmpeg.
void write_movies(const std::vector<RenderedFrame>& done, int fps, const fs::path& out, std::ostream* log) {
  std::vector<fs::path> pngs;
  for (const auto& f : done) pngs.emplace_back(f.png);
  const fs::path ogv = out / "movie.ogv", mp4 = out / "movie.mp4";
  write_ogv(pngs, fps, ogv);
  if (log) *log << "ibdem: movie " << ogv.string() << " (" << pngs.size() << " frames at " << fps << " fps)\n";
  const std::string ffmpeg = find_ffmpeg();
  if (ffmpeg.empty()) {
    if (log) *log << "ibdem: no ffmpeg on PATH: no movie.mp4 (movie.ogv is written; apt-get install ffmpeg for MP4)\n";
    return;
  }
  write_mp4(ffmpeg, pngs, fps, mp4);
  if (log) *log << "ibdem: movie " << mp4.string() << " (H.264, ffmpeg " << ffmpeg << ")\n";
}

// Whether every file a frame lists is in the run folder.
bool frame_files_present(const std::string& dir, const SeriesFrame& f) {
  for (const std::string* part : {&f.particles, &f.gas, &f.bodies})
    if (!part->empty() && !fs::is_regular_file(fs::path(dir) / *part)) return false;
  return true;
}

}  // namespace

std::string frame_png_name(std::size_t index) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%06zu.png", index);
  return name;
}

std::vector<RenderedFrame> render_run(const RenderOptions& o, std::ostream* log) {
  if (o.backend != offscreen_backend())
    throw InputError("render: --backend " + o.backend + ": this executable draws with " + offscreen_backend());
  if (o.width < 16 || o.height < 16 || o.width > 8192 || o.height > 8192)
    throw InputError("render: --width/--height " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                     ": expected whole numbers from 16 to 8192");
  const std::vector<SeriesFrame> frames = read_series(o.dir);
  const FrameStyle style = frame_style(o.dir, o.style);
  std::vector<std::size_t> todo;
  if (o.all) {
    // A run continued on another machine from a saved state
    // (scripts/run-state.sh) lists frames whose files stayed behind: --all
    // renders those that are here and says how many are not.
    std::size_t absent = 0;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      if (frame_files_present(o.dir, frames[i])) todo.push_back(i);
      else ++absent;
    }
    if (todo.empty())
      throw InputError("render: " + o.dir + ": none of the " + std::to_string(frames.size()) +
                       " frames listed in series.pvd is in frames/");
    if (absent && log)
      *log << "ibdem: render: " << absent << " of " << frames.size()
           << " frames listed in series.pvd are not in frames/ (written on another machine?); rendering the other "
           << todo.size() << "\n";
  } else if (o.frame) {
    if (*o.frame >= frames.size())
      throw InputError("render: --frame " + std::to_string(*o.frame) + ": the run has frames 0 to " +
                       std::to_string(frames.size() - 1));
    todo.push_back(*o.frame);
  } else {
    todo.push_back(frames.size() - 1);
  }
  const fs::path dir(o.dir), out = dir / "renders";
  fs::create_directories(out);
  FrameRenderer r(o.width, o.height);
  std::vector<RenderedFrame> done;
  for (std::size_t i : todo) {
    const auto t0 = std::chrono::steady_clock::now();
    const fs::path png = out / frame_png_name(i);
    r.render(dir, frames[i], style, png);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    done.push_back({i, frames[i].time, png.string(), s});
    if (log) {
      if (done.size() == 1) *log << "ibdem: render: " << r.description() << "\n";
      *log << "ibdem: frame " << i << " (t = " << frames[i].time << " s) -> " << png.string() << " (" << s
           << " s)\n";
    }
  }
  if (o.movie) write_movies(done, o.fps, out, log);
  return done;
}

}  // namespace ibdem::render
