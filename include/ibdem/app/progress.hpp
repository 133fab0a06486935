#pragma once
// Progress of a run: a bar on a terminal, one line every few seconds
// otherwise (or with --quiet).
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>

namespace ibdem {

class Progress {
 public:
  // out: where the lines go; line_seconds: wall time between lines when
  // out is not a terminal (a terminal's bar is redrawn every 0.25 s).
  explicit Progress(double end_time, bool quiet, std::FILE* out = stdout, double line_seconds = 5.0);
  // A resumed run: rate and ETA count from here, not from t = 0.
  void start_at(double t, std::uint64_t steps) {
    t0_ = t;
    steps0_ = checked_ = steps;
  }
  // Cheap to call every step: it looks at the clock once 1024 DEM steps
  // have passed since the last look. Counted in steps, not calls: one call
  // of a coupled scene is a whole gas step (~1,500 DEM steps in the
  // vibrated beds), and a count of calls gave one line per ~7 min there.
  void update(double t, std::uint64_t steps, std::size_t particles) {
    if (steps - checked_ < 1024) return;
    checked_ = steps;
    draw(t, steps, particles, false);
  }
  void done(double t, std::uint64_t steps, std::size_t particles) { draw(t, steps, particles, true); }
  // Whether update(t, steps, ...) will look at the clock (and may draw a line).
  bool looks(std::uint64_t steps) const { return steps - checked_ >= 1024; }
  // The run's health, appended to each line (called only when one is drawn).
  void set_health(std::function<std::string()> health) { health_ = std::move(health); }

 private:
  void draw(double t, std::uint64_t steps, std::size_t particles, bool final);
  double end_;
  std::FILE* out_;
  bool tty_;
  double line_seconds_;
  std::uint64_t checked_ = 0;
  double t0_ = 0;
  std::uint64_t steps0_ = 0;
  std::chrono::steady_clock::time_point start_, last_;
  std::function<std::string()> health_;
};

std::string format_duration(double seconds);

// Settling before t = 0 cannot be checkpointed and can take long: a line
// every 5 s of wall time with its simulated time and rms particle speed.
std::function<void(double t, double rms_speed)> settle_progress(double max_time, double rest_speed);

}  // namespace ibdem
