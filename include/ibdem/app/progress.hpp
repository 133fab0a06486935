#pragma once
// Progress of a run: a bar on a terminal, one line every few seconds
// otherwise (or with --quiet).
#include <chrono>
#include <cstdint>
#include <string>

namespace ibdem {

class Progress {
 public:
  Progress(double end_time, bool quiet);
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
  std::chrono::steady_clock::time_point start_, last_;
};

std::string format_duration(double seconds);

}  // namespace ibdem
