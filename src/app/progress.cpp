#include "ibdem/app/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ibdem {

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--";
  char buf[32];
  const long t = static_cast<long>(s + 0.5);
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%02ld:%02ld", t / 60, t % 60);
  return buf;
}

Progress::Progress(double end_time, bool quiet, std::FILE* out, double line_seconds)
    : end_(end_time), out_(out), tty_(!quiet && isatty(fileno(out))), line_seconds_(line_seconds),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

void Progress::draw(double t, std::uint64_t steps, std::size_t particles, bool final) {
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (!final && since < (tty_ ? 0.25 : line_seconds_)) return;
  last_ = now;
  const double wall = std::chrono::duration<double>(now - start_).count();
  const double frac = end_ > 0 ? std::min(1.0, t / end_) : 1.0;
  const double done = t - t0_;  // simulated in this run (since a resume)
  const double eta = done > 0 ? wall * std::max(0.0, end_ - t) / done : NAN;
  const double rate = wall > 0 ? static_cast<double>(steps - steps0_) * particles / wall : 0;
  const std::string health = health_ ? "  " + health_() : std::string();
  if (tty_) {
    const int width = 30, fill = static_cast<int>(frac * width);
    std::string bar(fill, '#');
    bar.resize(width, '.');
    std::fprintf(out_, "\r[%s] %5.1f%%  t = %.4g / %.4g s  wall %s  ETA %s  %.3g particle-steps/s%s ", bar.c_str(),
                 100 * frac, t, end_, format_duration(wall).c_str(), format_duration(eta).c_str(), rate, health.c_str());
    if (final) std::fputc('\n', out_);
  } else {
    std::fprintf(out_, "progress: %5.1f%%  t = %.4g / %.4g s  wall %s  ETA %s  %.3g particle-steps/s%s\n", 100 * frac,
                 t, end_, format_duration(wall).c_str(), format_duration(eta).c_str(), rate, health.c_str());
  }
  std::fflush(out_);
}

std::function<void(double, double)> settle_progress(double max_time, double rest_speed) {
  const auto start = std::chrono::steady_clock::now();
  auto last = start;
  return [=](double t, double rms) mutable {
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last).count() < 5.0) return;
    last = now;
    std::printf("settling: t = %.4g s (at most %.4g s)  rms speed %.3g m/s (at rest below %.3g)  wall %s\n", t,
                max_time, rms, rest_speed,
                format_duration(std::chrono::duration<double>(now - start).count()).c_str());
    std::fflush(stdout);
  };
}

}  // namespace ibdem
