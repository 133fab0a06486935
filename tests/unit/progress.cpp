// The progress lines of `ibdem run` (interface.md "Command line"): one
// line every few seconds when stdout is not a terminal, however many DEM
// steps one call of the run loop advances (a gas step of a coupled scene
// is ~1,500 DEM steps; a DEM-only scene advances one).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <string>

#include "ibdem/app/progress.hpp"

namespace {

// The lines Progress wrote to f.
std::string contents(std::FILE* f) {
  std::rewind(f);
  std::string s;
  for (int c; (c = std::fgetc(f)) != EOF;) s += static_cast<char>(c);
  return s;
}

int count_lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

// calls updates advancing steps_per_call DEM steps each, with a line
// interval of 0 s (every look at the clock draws a line).
std::string updates(int calls, std::uint64_t steps_per_call) {
  std::FILE* f = std::tmpfile();
  REQUIRE(f != nullptr);
  ibdem::Progress p(1.0, true, f, 0.0);
  p.start_at(0.0, 0);
  std::uint64_t steps = 0;
  for (int i = 0; i < calls; ++i) {
    steps += steps_per_call;
    p.update(1e-3 * (i + 1), steps, 100);
  }
  const std::string s = contents(f);
  std::fclose(f);
  return s;
}

}  // namespace

TEST_CASE("the clock is looked at every 1024 DEM steps, not every 1024 calls") {
  // One step per call (DEM only): 4096 steps give 4 looks.
  CHECK(count_lines(updates(4096, 1)) == 4);
  // 1,500 steps per call (a gas step): every call is a look. Counting calls
  // gave none in 10 calls, i.e. one line per ~7 min in the vibrated beds.
  CHECK(count_lines(updates(10, 1500)) == 10);
  CHECK(count_lines(updates(1023, 1)) == 0);
}

TEST_CASE("a line says the progress, simulated time, ETA and rate") {
  const std::string s = updates(1, 2048);
  CHECK(s.rfind("progress:   0.1%  t = 0.001 / 1 s  wall ", 0) == 0);
  CHECK(s.find("particle-steps/s\n") != std::string::npos);
}

TEST_CASE("no line before the interval has passed; the final one always") {
  std::FILE* f = std::tmpfile();
  REQUIRE(f != nullptr);
  ibdem::Progress p(1.0, true, f, 3600.0);
  for (std::uint64_t s = 1; s <= 10; ++s) p.update(0.1 * s, 2048 * s, 10);
  p.done(1.0, 20480, 10);
  const std::string s = contents(f);
  std::fclose(f);
  CHECK(count_lines(s) == 1);
  CHECK(s.rfind("progress: 100.0%  t = 1 / 1 s", 0) == 0);
}

TEST_CASE("each line carries the run's health, asked for only when a line is drawn") {
  std::FILE* f = std::tmpfile();
  REQUIRE(f != nullptr);
  ibdem::Progress p(1.0, true, f, 3600.0);
  int asked = 0;
  p.set_health([&] {
    ++asked;
    return std::string("KE 1.5e-06 J  contacts 12  overlap 0.004");
  });
  for (std::uint64_t s = 1; s <= 10; ++s) p.update(0.1 * s, 2048 * s, 10);
  p.done(1.0, 20480, 10);
  const std::string s = contents(f);
  std::fclose(f);
  CHECK(asked == 1);  // the final line only: no other was due
  CHECK(s.find("particle-steps/s  KE 1.5e-06 J  contacts 12  overlap 0.004\n") != std::string::npos);
}

TEST_CASE("durations are h:mm:ss from an hour, mm:ss below, --:-- when unknown") {
  CHECK(ibdem::format_duration(59.4) == "00:59");
  CHECK(ibdem::format_duration(3725) == "1:02:05");
  CHECK(ibdem::format_duration(-1) == "--:--");
  CHECK(ibdem::format_duration(NAN) == "--:--");
}
