// ibdem: the command line (interface.md "Command line").
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <iomanip>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "ibdem/app/run.hpp"
#include "ibdem/app/study.hpp"
#include "ibdem/geometry/stl_surface.hpp"
#include "ibdem/io/checkpoint_file.hpp"
#include "ibdem/render/probe_plots.hpp"
#include "ibdem/render/frame_worker.hpp"
#include "ibdem/render/render_run.hpp"
#include "ibdem/render/study_plot.hpp"
#include "ibdem/scene/loader.hpp"
#include "ibdem/scene/schema.hpp"
#include "ibdem/util/error.hpp"
#include "ibdem/util/mpi_env.hpp"
#include "ibdem/version.hpp"

namespace ibdem {
std::string library_versions();
}

namespace {

// Help: one entry per command (`ibdem COMMAND --help`); `ibdem --help`
// prints them all.
struct CommandHelp {
  const char* name;
  const char* usage;    // the command line
  const char* options;  // its options, or "" (render: kRenderHelp)
};

const CommandHelp kCommands[] = {
    {"run", "ibdem run SCENE.toml [--out DIR] [--end-time T] [--threads N] [--quiet] [--resume | --overwrite]\n"
            "          [--set KEY=VALUE ...]",
     R"(run options:
  --out DIR       output folder (default: runs/<scene name>); a folder that holds an
                  earlier run is refused unless --resume or --overwrite
  --end-time T    simulated time in s (default: [scene] end_time)
  --threads N     worker threads (default: all cores)
  --quiet         a progress line every few seconds instead of a bar
  --resume        continue from DIR/checkpoint.h5 (DIR: --out or runs/<scene name>);
                  `ibdem run --resume DIR` finds the scene from the checkpoint
                  (give the run's --set options again)
  --overwrite     remove the earlier run's outputs in DIR first (report.json,
                  checkpoint.h5, series.pvd, scene.resolved.toml, gas_steps.csv,
                  probes/, frames/, renders/); other files stay
  --set KEY=VALUE change one scene key for this run (also for check, study; repeatable):
                  a dotted KEY and a TOML VALUE, checked like the file's keys, e.g.
                  --set dem.rayleigh_fraction=0.1 --set gas.cells=[40,60]
                  --set bodies.0.shape.radius=1e-3 (numbers index [[...]] arrays from 0)
)"},
    {"check", "ibdem check SCENE.toml [--set KEY=VALUE ...] [--ranks N]",
     R"(check: validate the scene, print the set-up (species, walls by face, gas, bodies) and
  the stability report (every time-step limit, used against allowed); runs nothing.
  Refuses (exit 2) what `run` would refuse for static reasons.
  --ranks N   also what `mpirun -np N ibdem run` refuses (slabs too thin, too few gas
              cells) and how it divides the scene (under mpirun: its rank count)
)"},
    {"render", "ibdem render DIR [--frame N | --all] [--movie] [--width W --height H] [--backend osmesa|egl]", ""},
    {"plot", "ibdem plot DIR [DIR2 ...] [--probe NAME] [--columns a,b] [--out FILE.png] [--width W --height H]\n"
             "           [--labels L1,L2] [--title T]",
     R"(plot options (probe CSVs as charts, docs/plots.md):
  --probe NAME    plot only this probe (default: every probe of the first DIR)
  --columns a,b   the columns to draw against t (default: chosen per probe type)
  --out FILE.png  the image (with --probe; default: DIR/renders/plot_<probe>.png)
  --width W --height H   image size in pixels (default: 1280 x 720)
  --labels L1,L2  legend names of the run folders (default: the folder names)
  --title T       the chart title (default: probe name and type)
  several DIRs: the same probe of each run on one plot, one line per run,
  into the first DIR as renders/plot_<probe>_overlay.png
)"},
    {"geometry", "ibdem geometry FILE.stl [--units mm] [--repair OUT.stl]",
     R"(geometry: read an STL surface as a body would, report its size, triangles, whether
  it is closed and consistently oriented, what was repaired (small holes filled,
  self-intersections removed, each where, with the volume change and the largest
  vertex move) and the problems left (exit 2 if it is not usable as an immersed body).
  --units mm      the file is in millimetres
  --repair OUT    write the surface as the bodies use it (binary STL, the file's units)
)"},
    {"study", "ibdem study SCENE.toml --vary KEY=V1,V2,... --metric PROBE.VALUE [--reference X] [--out DIR]\n"
              "            [--finest first|last] [--end-time T] [--threads N] [--set KEY=VALUE ...]",
     R"(study options (error against run time, docs/accuracy.md):
  --vary KEY=V1,V2,...   the key and its values, one run each (arrays: gas.cells=[20,30],[40,60])
  --metric PROBE.VALUE   a key of that probe's summary in report.json, e.g. bounce.vy_final
  --reference X          the exact value of the metric (default: the most refined run:
                         cells, segments, tessellation larger; time_step, rayleigh_fraction,
                         tolerance, skin smaller; other keys need --reference or --finest)
  --finest first|last    which value is the most refined, for other keys
  --out DIR              default runs/<scene name>_study_<KEY>; runs go to DIR/<n>_<value>
                         (their earlier outputs are replaced)
  --end-time T, --threads N   passed to every run
  writes DIR/study.csv, DIR/study.json and DIR/study.png (error against wall time, log-log),
  and prints the observed order: slope of log(error) against log(h), h = 1/cells (mean
  over the axes that change) for counts, the value itself otherwise
)"},
};

const char* kUsageTail = R"(exit codes: 0 done, 1 the run failed, 2 bad input, 130 interrupted
--help-scene [TABLE] prints every scene key (or those of one table, e.g. gas, domain.walls)
with its type, unit, default and range. `ibdem COMMAND --help`: one command.
)";

std::string command_help(const CommandHelp& c) {
  std::string o = std::string("usage:\n  ") + c.usage + "\n\n";
  o += *c.options ? c.options : ibdem::render::kRenderHelp;
  return o;
}

std::string full_help() {
  std::string o = "ibdem: DEM-CFD with an immersed boundary method for gas-particle flows\n\nusage:\n";
  for (const auto& c : kCommands) o += std::string("  ") + c.usage + "\n";
  o += "  ibdem --version | --help | --help-scene [TABLE]\n\n";
  for (const auto& c : kCommands)
    if (*c.options) o += std::string(c.options) + "\n";
  o += kUsageTail;
  o += "\n";
  o += ibdem::render::kRenderHelp;
  return o;
}

// `ibdem COMMAND --help` or `-h` anywhere among the command's arguments.
const CommandHelp* asks_help(const std::string& cmd, const std::vector<std::string>& rest) {
  for (const auto& a : rest)
    if (a == "--help" || a == "-h")
      for (const auto& c : kCommands)
        if (cmd == c.name) return &c;
  return nullptr;
}

void on_signal(int) { ibdem::g_interrupted.store(true); }

[[noreturn]] void bad_option(const std::string& what) {
  throw ibdem::InputError(what + " (see ibdem --help)");
}

double parse_number(const std::string& opt, const std::string& v) {
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !(x > 0)) bad_option(opt + " " + v + ": expected a positive number");
  return x;
}

int parse_threads(const std::string& v) {
  const double t = parse_number("--threads", v);
  if (t != static_cast<int>(t) || t > 1024) bad_option("--threads " + v + ": expected a whole number from 1 to 1024");
  return static_cast<int>(t);
}

// Under mpirun rank 0 alone speaks: the others' standard output goes nowhere.
bool quiet_unless_rank_0() {
  return ibdem::launched_rank() == 0 || std::freopen("/dev/null", "w", stdout) != nullptr;
}

int cmd_run(const std::vector<std::string>& a) {
  // Under mpirun -np N (N > 1): MPI from the start.
  if (ibdem::launched_ranks() > 1) {
    ibdem::ensure_mpi();
    if (!quiet_unless_rank_0()) return ibdem::kExitRunFailed;
  }
  ibdem::RunOptions o;
  std::string scene;
  std::vector<std::string> overrides;
  for (std::size_t i = 0; i < a.size(); ++i) {
    auto value = [&]() -> std::string {
      if (i + 1 >= a.size()) bad_option(a[i] + " needs a value");
      return a[++i];
    };
    if (a[i] == "--out") {
      o.out_dir = value();
      if (o.out_dir.empty()) bad_option("run: --out needs a folder name, not an empty one");
    } else if (a[i] == "--end-time") { const std::string v = value(); o.end_time = parse_number("--end-time", v); }
    else if (a[i] == "--threads") o.threads = parse_threads(value());
    else if (a[i] == "--quiet") o.quiet = true;
    else if (a[i] == "--resume") o.resume = true;
    else if (a[i] == "--overwrite") o.overwrite = true;
    else if (a[i] == "--set") overrides.push_back(value());
    else if (!a[i].empty() && a[i][0] == '-') bad_option("run: unknown option " + a[i]);
    else if (scene.empty()) scene = a[i];
    else bad_option("run: more than one scene file given (" + scene + ", " + a[i] + ")");
  }
  if (scene.empty()) bad_option("run: no scene file given");
  if (o.resume && o.overwrite) bad_option("run: --resume continues the run in the folder, --overwrite replaces it; give one");
  // `ibdem run --resume DIR`: the scene that wrote DIR/checkpoint.h5.
  if (std::filesystem::is_directory(scene)) {
    if (!o.resume) bad_option("run: " + scene + " is a folder; give a scene file, or --resume to continue that run");
    const ibdem::CheckpointReader r((std::filesystem::path(scene) / "checkpoint.h5").string());
    if (o.out_dir.empty()) o.out_dir = scene;
    scene = r.read_text("run/scene_file");
  }
  const ibdem::Scene s = ibdem::load_scene(scene, overrides);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::optional<ibdem::render::FrameWorker> frames;  // [render] frames = true: PNGs during the run
  if (s.render.frames && ibdem::mpi_rank() == 0) {
    frames.emplace();
    o.on_frame = [&](const std::string& dir, std::size_t i, double t) { frames->push(dir, i, t); };
  }
  const ibdem::RunResult r = ibdem::run_scene(s, o);
  if (frames) frames->finish(&std::cout);
  std::cout << "ibdem: " << r.status << "; output in " << r.out_dir << " (report.json)\n";
  if (!r.message.empty()) std::cerr << "ibdem: " << r.message << "\n";
  return r.exit_code;
}

int cmd_check(const std::vector<std::string>& a) {
  // Under mpirun: what a run on that many ranks refuses, said by rank 0
  // alone (another rank's exit 2 would have mpirun end rank 0 before it speaks).
  int ranks = ibdem::launched_ranks();
  if (ibdem::launched_rank() != 0) return ibdem::kExitDone;
  std::string scene;
  std::vector<std::string> overrides;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] == "--set") {
      if (i + 1 >= a.size()) bad_option("--set needs a value KEY=VALUE");
      overrides.push_back(a[++i]);
    } else if (a[i] == "--ranks") {
      if (i + 1 >= a.size()) bad_option("--ranks needs a number of MPI ranks");
      const std::string v = a[++i];
      const double n = parse_number("--ranks", v);
      if (n != static_cast<int>(n) || n < 1 || n > 1e6) bad_option("--ranks " + v + ": expected a whole number from 1");
      ranks = static_cast<int>(n);
    } else if (!a[i].empty() && a[i][0] == '-') bad_option("check: unknown option " + a[i]);
    else if (scene.empty()) scene = a[i];
    else bad_option("check: expected exactly one scene file (" + scene + ", " + a[i] + ")");
  }
  if (scene.empty()) bad_option("check: expected exactly one scene file");
  const ibdem::Scene s = ibdem::load_scene(scene, overrides);
  ibdem::check_scene(s, std::cout, ranks);
  std::cout << "ibdem: " << scene << " is valid\n";
  return ibdem::kExitDone;
}

double parse_real(const std::string& opt, const std::string& v) {
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !std::isfinite(x)) bad_option(opt + " " + v + ": expected a number");
  return x;
}

// The study chart: error against wall time, each point labelled with its value.
void plot_study(const ibdem::StudyResult& r, const std::string& png) {
  ibdem::render::LogLogChart c;
  std::ostringstream title;
  title << std::setprecision(3) << "study of " << r.key << ": " << r.metric;
  if (r.order_h) title << ", observed order " << *r.order_h;
  c.title = title.str();
  c.x_title = "wall time (s)";
  c.y_title = "error of " + r.metric + " (absolute)";
  for (const auto& run : r.runs)
    if (run.ok && !run.reference && run.error > 0) {
      std::ostringstream l;
      // Arrays by their slug (40x60): the legend shows brackets as parentheses.
      l << std::setprecision(3) << (run.value.find('[') != std::string::npos ? run.slug : run.value) << ": " << run.error;
      c.points.push_back({run.wall_seconds, run.error, l.str()});
    }
  if (r.order_wall) {
    c.slope = r.order_wall;
    std::ostringstream l;
    l << std::setprecision(3) << "fit: error ~ wall^" << *r.order_wall;
    c.slope_label = l.str();
  }
  ibdem::render::plot_log_log(c, png);
}

int cmd_study(const std::vector<std::string>& a) {
  ibdem::StudyOptions o;
  for (std::size_t i = 0; i < a.size(); ++i) {
    auto value = [&]() -> std::string {
      if (i + 1 >= a.size()) bad_option(a[i] + " needs a value");
      return a[++i];
    };
    if (a[i] == "--vary") {
      if (!o.key.empty()) bad_option("study: --vary is given twice; a study varies one key");
      const std::string v = value();
      const auto eq = v.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == v.size())
        bad_option("study: --vary " + v + ": expected KEY=V1,V2,..., e.g. --vary dem.rayleigh_fraction=0.4,0.2,0.1");
      o.key = v.substr(0, eq);
      o.values = ibdem::split_study_values(v.substr(eq + 1));
    } else if (a[i] == "--metric") o.metric = value();
    else if (a[i] == "--reference") { const std::string v = value(); o.reference = parse_real("--reference", v); }
    else if (a[i] == "--finest") {
      o.finest = value();
      if (o.finest != "first" && o.finest != "last") bad_option("study: --finest " + o.finest + ": expected first or last");
    } else if (a[i] == "--out") o.out_dir = value();
    else if (a[i] == "--end-time") { const std::string v = value(); o.end_time = parse_number("--end-time", v); }
    else if (a[i] == "--threads") o.threads = parse_threads(value());
    else if (a[i] == "--set") o.overrides.push_back(value());
    else if (!a[i].empty() && a[i][0] == '-') bad_option("study: unknown option " + a[i]);
    else if (o.scene.empty()) o.scene = a[i];
    else bad_option("study: more than one scene file given (" + o.scene + ", " + a[i] + ")");
  }
  if (o.scene.empty()) bad_option("study: no scene file given");
  if (o.key.empty()) bad_option("study: --vary KEY=V1,V2,... is required");
  if (o.metric.empty()) bad_option("study: --metric PROBE.VALUE is required (a key of a probe's summary in report.json)");
  o.plot = plot_study;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const ibdem::StudyResult r = ibdem::run_study(o, std::cout);
  return r.exit_code;
}

long parse_count(const std::string& opt, const std::string& v, long lo, long hi) {
  char* end = nullptr;
  const long x = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || x < lo || x > hi)
    bad_option(opt + " " + v + ": expected a whole number from " + std::to_string(lo) + " to " + std::to_string(hi));
  return x;
}

std::vector<std::string> split_list(const std::string& opt, const std::string& v) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const auto comma = v.find(',', start);
    out.push_back(v.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (out.back().empty()) bad_option(opt + " " + v + ": expected names separated by commas, none empty");
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

int cmd_plot(const std::vector<std::string>& a) {
  ibdem::render::PlotOptions o;
  for (std::size_t i = 0; i < a.size(); ++i) {
    auto value = [&]() -> std::string {
      if (i + 1 >= a.size()) bad_option(a[i] + " needs a value");
      return a[++i];
    };
    if (a[i] == "--probe") o.probe = value();
    else if (a[i] == "--columns") { const std::string v = value(); o.columns = split_list("--columns", v); }
    else if (a[i] == "--out") o.out = value();
    else if (a[i] == "--width") { const std::string v = value(); o.width = static_cast<int>(parse_count("--width", v, 64, 8192)); }
    else if (a[i] == "--height") { const std::string v = value(); o.height = static_cast<int>(parse_count("--height", v, 64, 8192)); }
    else if (a[i] == "--labels") { const std::string v = value(); o.labels = split_list("--labels", v); }
    else if (a[i] == "--title") o.title = value();
    else if (!a[i].empty() && a[i][0] == '-') bad_option("plot: unknown option " + a[i]);
    else o.dirs.push_back(a[i]);
  }
  if (o.dirs.empty()) bad_option("plot: no run folder given");
  const auto r = ibdem::render::plot_probes(o, &std::cout);
  std::cout << "ibdem: " << r.plots.size() << " plot(s) written";
  if (!r.skipped.empty()) std::cout << ", " << r.skipped.size() << " probe(s) skipped";
  std::cout << "\n";
  return ibdem::kExitDone;
}

// The STL pipeline's report (stl_surface.hpp); exit 0 if the surface can
// bound an immersed body, else the problems as bad input (exit 2).
int cmd_geometry(const std::vector<std::string>& a) {
  std::string file, units = "m", repair_out;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] == "--units") {
      if (i + 1 >= a.size()) bad_option("--units needs a value (m or mm)");
      units = a[++i];
    } else if (a[i] == "--repair") {
      if (i + 1 >= a.size() || a[i + 1].empty()) bad_option("--repair needs the file to write, e.g. --repair fixed.stl");
      repair_out = a[++i];
    } else if (!a[i].empty() && a[i][0] == '-') bad_option("geometry: unknown option " + a[i]);
    else if (file.empty()) file = a[i];
    else bad_option("geometry: more than one file given (" + file + ", " + a[i] + ")");
  }
  if (file.empty()) bad_option("geometry: no STL file given");
  const double scale = ibdem::stl_unit_scale(units, "--units");
  ibdem::TriangleSurface repaired;
  const ibdem::SurfaceReport r = ibdem::inspect_stl(file, scale, &repaired);
  if (!repair_out.empty() && std::filesystem::exists(repair_out) &&
      std::filesystem::equivalent(repair_out, file))
    bad_option("geometry: --repair " + repair_out + " is the file read; write the repaired surface to another file");
  const auto point = [](const ibdem::Vec<3>& p) {
    std::ostringstream s;
    s << std::setprecision(6) << "(" << p[0] << ", " << p[1] << ", " << p[2] << ")";
    return s.str();
  };
  std::ostream& o = std::cout;
  o << std::setprecision(6);
  o << file << ": " << r.format << " STL, units " << units << " (x " << r.scale << " to m)\n"
    << "  triangles read       " << r.triangles_read << "\n"
    << "  vertices             " << r.vertices << " (" << r.duplicate_vertices_merged << " duplicates merged)\n"
    << "  triangles kept       " << r.triangles << " (" << r.degenerate_faces_dropped << " degenerate, "
    << r.duplicate_faces_dropped << " duplicate dropped; " << r.faces_reoriented << " reoriented"
    << (r.repaired() ? "; after the repair below" : "") << ")\n"
    << "  bounding box         " << point(r.lower) << " .. " << point(r.upper) << " m\n";
  if (units != "m")
    o << "                       " << point(r.lower * (1 / r.scale)) << " .. " << point(r.upper * (1 / r.scale)) << " "
      << units << " (the file's units)\n";
  o << "  area                 " << r.area << " m^2\n"
    << "  enclosed volume      " << r.mass.volume << " m^3\n"
    << "  centroid             " << point(r.mass.centroid) << " m\n"
    << "  inertia about the centroid at unit density (kg m^2 per kg/m^3):\n";
  for (int i = 0; i < 3; ++i) {
    o << "    ";
    for (int j = 0; j < 3; ++j) o << std::setw(14) << r.mass.inertia[3 * i + j];
    o << "\n";
  }
  o << "  components           " << r.components << "\n"
    << "  border edges         " << r.border_edges << "\n"
    << "  non-manifold         " << r.non_manifold_edges << " edges, " << r.non_manifold_vertices << " vertices\n"
    << "  self-intersections   " << r.self_intersections << " pairs of triangles\n";
  for (const auto& n : r.notes) o << "  note: " << n << "\n";
  // CAD exports are mostly in millimetres: a part read in metres that spans
  // 5 m or more is likely one of them.
  double span = 0;
  for (int k = 0; k < 3; ++k) span = std::max(span, r.upper[k] - r.lower[k]);
  if (units == "m" && span >= 5)
    o << "  warning: read in metres the part spans " << span << " m; if the file is in millimetres (most CAD "
      << "exports are), give --units mm here and units = \"mm\" in [[bodies]]\n";
  for (const auto& p : r.problems) o << "  problem: " << p << "\n";
  if (!r.usable()) throw ibdem::InputError(ibdem::problems_message(r));
  o << "ibdem: " << file << " is a closed surface" << (r.repaired() ? " once repaired" : "")
    << "; usable as an immersed body\n";
  if (!repair_out.empty()) {
    ibdem::write_stl(repair_out, repaired, scale, "ibdem geometry --repair of " + std::filesystem::path(file).filename().string());
    o << "ibdem: wrote the " << (r.repaired() ? "repaired" : "checked (unchanged)") << " surface to " << repair_out
      << " (" << repaired.triangles.size() << " triangles, " << units << ")\n";
  }
  return ibdem::kExitDone;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  // Past a file-size limit (ulimit -f) a write fails with EFBIG, which the
  // writers report, instead of the signal ending the process.
  std::signal(SIGXFSZ, SIG_IGN);
  try {
    if (args.empty() || args[0] == "--help" || args[0] == "-h") {
      std::cout << full_help();
      return args.empty() ? ibdem::kExitBadInput : ibdem::kExitDone;
    }
    if (args[0] == "--version") {
      std::cout << "ibdem " << IBDEM_VERSION << "\nbuilt with " << ibdem::library_versions() << "\n";
      return ibdem::kExitDone;
    }
    if (args[0] == "--help-scene") {
      if (args.size() > 2) bad_option("--help-scene takes at most one table name");
      std::cout << (args.size() == 2 ? ibdem::schema::describe(args[1]) : ibdem::schema::describe());
      return ibdem::kExitDone;
    }
    const std::string cmd = args[0];
    const std::vector<std::string> rest(args.begin() + 1, args.end());
    if (const CommandHelp* h = asks_help(cmd, rest)) {
      std::cout << command_help(*h);
      return ibdem::kExitDone;
    }
    if (cmd == "run") return cmd_run(rest);
    if (cmd == "check") return cmd_check(rest);
    if (cmd == "geometry") return cmd_geometry(rest);
    if (cmd == "render") return ibdem::render::render_command(rest);
    if (cmd == "plot") return cmd_plot(rest);
    if (cmd == "study") return cmd_study(rest);
    bad_option("unknown command '" + cmd + "'");
  } catch (const ibdem::InputError& e) {
    if (ibdem::mpi_rank() == 0 && ibdem::launched_rank() == 0)  // every rank found the same
      std::cerr << "ibdem: error: " << e.what() << "\n";
    return ibdem::kExitBadInput;
  } catch (const ibdem::RunError& e) {
    std::cerr << "ibdem: run failed: " << e.what() << "\n";
    return ibdem::kExitRunFailed;
  } catch (const ibdem::Interrupted& e) {
    std::cerr << "ibdem: " << e.what() << "\n";
    return ibdem::kExitInterrupted;
  } catch (const std::exception& e) {
    std::cerr << "ibdem: run failed: " << e.what() << "\n";
    return ibdem::kExitRunFailed;
  }
}
