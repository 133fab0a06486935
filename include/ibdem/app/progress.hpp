#pragma once
// Progress of a run: a bar on a terminal, one line every few seconds
// otherwise (or with --quiet).
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

namespace ibdem {

class Progress {
 public:
  Progress(double end_time, bool quiet);
  // A resumed run: rate and ETA count from here, not from t = 0.
  void start_at(double t, std::uint64_t steps) {
    t0_ = t;
    steps0_ = steps;
  }
  // Cheap to call every step: it only looks at the clock every 1024 calls.
  void update(double t, std::uint64_t steps, std::size_t particles) {
    if ((++calls_ & 1023u) == 0) draw(t, steps, particles, false);
  }
  void done(double t, std::uint64_t steps, std::size_t particles) { draw(t, steps, particles, true); }

 private:
  void draw(double t, std::uint64_t steps, std::size_t particles, bool final);
  double end_;
  bool tty_;
  std::uint32_t calls_ = 0;
  double t0_ = 0;
  std::uint64_t steps0_ = 0;
  std::chrono::steady_clock::time_point start_, last_;
};

std::string format_duration(double seconds);

// Settling before t = 0 cannot be checkpointed and can take long: a line
// every 5 s of wall time with its simulated time and rms particle speed.
std::function<void(double t, double rms_speed)> settle_progress(double max_time, double rest_speed);

}  // namespace ibdem
