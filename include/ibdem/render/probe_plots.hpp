#pragma once
// `ibdem plot DIR [DIR2 ...]`: PNG plots of a run's probes (DIR/probes/*.csv)
// drawn with VTK's charts (vtkChartXY) on the headless OSMesa context
// (docs/plots.md). Several run folders: the same probe of each run on one
// plot, one line per run, with a legend.
#include <iosfwd>
#include <string>
#include <vector>

namespace ibdem::render {

struct PlotOptions {
  std::vector<std::string> dirs;     // run folders; the first one gets the PNGs
  std::string probe;                 // one probe by name; "" = every probe of the first run
  std::vector<std::string> columns;  // columns to draw; empty = the probe type's default
  std::string out;                   // the PNG (one probe only); "" = DIR/renders/plot_<probe>[_overlay].png
  int width = 1280, height = 720;
  std::vector<std::string> labels;   // one per run folder; default: the folder names
  std::string title;                 // default: the probe name and type
};

struct PlotAxis {
  std::string title;
  std::vector<std::string> lines;  // legend entries of the lines on this axis
};

struct ProbePlot {
  std::string probe, type, png;
  PlotAxis x, left, right;  // right.title empty: no right axis
  bool histogram = false;
  double seconds = 0;       // wall time to read, draw and write
};

struct PlotRun {
  std::vector<ProbePlot> plots;
  std::vector<std::string> skipped;  // "<probe>: <why>"
};

// Draws the plots asked for; one line per plot or skipped probe goes to
// `log` if given. Bad options or input (a missing folder or probe, a
// malformed CSV, unknown columns): InputError. OpenGL or I/O: RunError.
PlotRun plot_probes(const PlotOptions& o, std::ostream* log);

}  // namespace ibdem::render
