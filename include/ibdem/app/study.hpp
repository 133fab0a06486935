#pragma once
// `ibdem study SCENE --vary KEY=V1,V2,... --metric PROBE.VALUE` (interface.md
// "Command line", docs/accuracy.md): runs the scene once per value of one
// key, compares a probe summary with a reference (a given number, or the
// most refined run) and measures the error against the wall time it cost,
// with the observed order of convergence.
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace ibdem {

struct StudyResult;

struct StudyOptions {
  std::string scene;                  // the scene file
  std::string key;                    // the dotted key varied (as for --set)
  std::vector<std::string> values;    // its TOML values, split by split_study_values
  std::string metric;                 // PROBE.VALUE: a key of that probe's summary
  std::optional<double> reference;    // --reference X; else the most refined run
  std::string finest;                 // "" | "first" | "last": which value is the most refined
  std::vector<std::string> overrides; // --set KEY=VALUE applied to every run
  std::string out_dir;                // "" = runs/<scene>_study_<key>
  std::optional<double> end_time;     // passed to every run
  int threads = 0;
  bool quiet = true;                  // the runs print progress lines, not bars
  // Draws DIR/study.png from the result (ibdem_render, wired in main.cpp).
  std::function<void(const StudyResult&, const std::string& png)> plot;
};

struct StudyRun {
  std::string value, slug, dir;
  double h = 0;                 // the resolution measure (see refinement())
  bool ok = false;              // completed, and the metric is finite
  std::string status;           // completed | failed | interrupted | bad input
  std::string message;
  double metric = 0, error = 0, relative_error = 0, wall_seconds = 0;
  unsigned long long dem_steps = 0, gas_steps = 0;
  bool reference = false;       // the run the others are compared with
};

struct StudyResult {
  std::string scene, key, metric, out_dir, csv, png;
  std::string refinement;       // how "most refined" was decided, in words
  double reference = 0;
  std::string reference_from;   // "--reference" or the value of the reference run
  std::vector<StudyRun> runs;
  // Least-squares slopes of log(error) against log(h) and against
  // log(wall seconds), over the non-reference runs with nonzero error;
  // empty when fewer than two such runs.
  std::optional<double> order_h, order_wall;
  int fitted = 0;               // runs in the fits
  // 0; 1 if every run failed or the reference run did; 130 if interrupted.
  int exit_code = 0;
};

// Splits V1,V2,... at the commas outside brackets, braces and quotes:
// "[20,30],[40,60]" -> "[20,30]", "[40,60]". InputError for an empty value
// or unbalanced brackets.
std::vector<std::string> split_study_values(const std::string& list, const std::string& option = "--vary");

// How a key's values order by refinement: +1 larger is finer (cells,
// segments, tessellation), -1 smaller is finer (time_step,
// rayleigh_fraction, tolerance, skin), 0 unknown (--reference or --finest).
int refinement_direction(const std::string& key);

// The resolution measure h of a value: for a count (direction +1), 1 / n,
// for an array of counts the mean of 1 / n over the axes whose count
// differs between the values (`all`; every axis if none differs); for the
// other keys the value itself. nullopt when the value is not a positive
// number (or array of them).
std::optional<double> study_h(const std::string& key, const std::string& value, const std::vector<std::string>& all);

// The index of the most refined value (smallest h for a known key, or as
// --finest says); InputError when it cannot be told.
std::size_t finest_value(const std::string& key, const std::vector<std::string>& values, const std::string& finest,
                         std::string* how = nullptr);

// A folder-name form of a value: "[20,30]" -> "20x30", "1e-6" -> "1e-6".
std::string value_slug(const std::string& value);

// Least-squares slope of log(y) against log(x).
std::optional<double> log_log_slope(const std::vector<double>& x, const std::vector<double>& y);

// Runs the study, writes DIR/study.csv (and study.png through o.plot), and
// prints the table and the observed orders to `log`. InputError for bad
// input (found before any run, or from the first completed run for an
// unknown summary key).
StudyResult run_study(const StudyOptions& o, std::ostream& log);

}  // namespace ibdem
