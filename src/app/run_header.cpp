// The start-up header of `ibdem run` (run_header.hpp).
#include "ibdem/app/run_header.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

namespace ibdem {

std::string format_bytes(double b) {
  std::ostringstream o;
  o << std::setprecision(3);
  if (b < 1e6) o << b / 1e3 << " kB";
  else if (b < 1e9) o << b / 1e6 << " MB";
  else o << b / 1e9 << " GB";
  return o.str();
}

namespace {

std::string hms(double s) {
  std::ostringstream o;
  const long t = std::lround(s);
  if (t >= 3600) o << t / 3600 << " h " << (t % 3600) / 60 << " min";
  else if (t >= 60) o << t / 60 << " min " << t % 60 << " s";
  else o << std::setprecision(2) << s << " s";
  return o.str();
}

}  // namespace

std::vector<std::string> output_warnings(const Scene& s, const RunPlan& p) {
  std::vector<std::string> w;
  if (p.frames > 10000) {
    std::ostringstream m;
    m << "[output] interval = " << s.output.interval << " s writes " << p.frames << " frames (about "
      << format_bytes(p.frames * p.frame_bytes) << "); more than 10,000 is rarely meant: raise the interval";
    w.push_back(m.str());
  }
  const double step = p.dem_dt > 0 ? p.dem_dt : p.gas_dt;
  if (s.output.checkpoint_interval > 0 && step > 0 && s.output.checkpoint_interval < 10 * step) {
    std::ostringstream m;
    m << "[output] checkpoint_interval = " << s.output.checkpoint_interval << " s is a checkpoint every "
      << std::max(1.0, std::round(s.output.checkpoint_interval / step)) << " steps; each writes "
      << format_bytes(p.checkpoint_bytes) << ": the run will spend its time writing them";
    w.push_back(m.str());
  }
  if (p.gas_dt > s.end_time) {  // one gas step is the whole run
    std::ostringstream m;
    m << "[gas] time_step = " << p.gas_dt << " s: the run ends at t = " << p.end_time
      << " s, the whole gas step nearest [scene] end_time = " << s.end_time << " s";
    w.push_back(m.str());
  }
  if (p.probe_bytes > 1e9) {
    std::ostringstream m;
    m << "the " << p.probe_files << " probe files will take about " << format_bytes(p.probe_bytes)
      << ": give the probes an interval (a probe without one writes a row every step)";
    w.push_back(m.str());
  }
  return w;
}

void print_run_header(std::ostream& o, const Scene& s, const std::string& out_dir, const RunPlan& p,
                      const std::vector<std::string>& warnings) {
  o << "ibdem run: " << s.name << " (" << s.file << ") -> " << out_dir << "\n";
  o << "  t = " << p.start_time << " -> " << p.end_time << " s:";
  if (p.dem_dt > 0) o << " DEM step " << p.dem_dt << " s, " << p.steps << " steps";
  if (p.gas_dt > 0) o << (p.dem_dt > 0 ? ";" : "") << " gas step " << p.gas_dt << " s, " << p.gas_steps << " steps";
  o << "\n";
  o << "  frames: " << p.frames << " due";
  if (p.frames > 0) o << " (about " << format_bytes(p.frame_bytes) << " each, " << format_bytes(p.frames * p.frame_bytes) << ")";
  o << "; checkpoints: " << p.checkpoints << " due, each replacing the last (about " << format_bytes(p.checkpoint_bytes)
    << ")";
  if (p.probe_files > 0) o << "; probes: " << p.probe_files << " files, about " << format_bytes(p.probe_bytes);
  o << "\n";
  for (const auto& w : warnings) o << "warning: " << w << "\n";
  o << std::flush;
}

void print_estimate(std::ostream& o, double wall_seconds, std::uint64_t steps_done, std::uint64_t steps_left) {
  if (steps_done == 0) return;
  o << "  estimated wall time: " << hms(wall_seconds / steps_done * steps_left) << " more (from the first "
    << steps_done << " steps, " << hms(wall_seconds) << ")\n"
    << std::flush;
}

}  // namespace ibdem
