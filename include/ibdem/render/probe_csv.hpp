#pragma once
// A run's probe files (interface.md "What a run writes"): DIR/probes/<name>.csv,
// one header line then rows of numbers, and the probe types from
// DIR/scene.resolved.toml [[probes]]. No VTK here.
#include <string>
#include <vector>

namespace ibdem::render {

struct ProbeTable {
  std::string path;                       // the CSV file
  std::vector<std::string> columns;       // from the header line
  std::vector<std::vector<double>> rows;  // every row has columns.size() values; nan/inf allowed

  // Index of a column, or -1.
  int column(const std::string& name) const;
};

// Reads a probe CSV. Throws InputError naming the file (and the line) if it
// cannot be read, has no header, a cell that is not a number or a row with
// the wrong number of values. A file with a header and no rows is valid.
ProbeTable read_probe_csv(const std::string& path);

struct ProbeEntry {
  std::string name, type;   // type "" if the run's scene does not list it
  std::string component;    // velocity_histogram: "x", "y", "z" or "magnitude"
  std::string split;        // annulus_void_fraction: "top_bottom" or "left_right"
};

// The probes of a run folder: the [[probes]] of DIR/scene.resolved.toml in
// scene order, then any other DIR/probes/*.csv (type ""), by name. Throws
// InputError if DIR is not a folder or scene.resolved.toml is not TOML.
std::vector<ProbeEntry> list_run_probes(const std::string& dir);

}  // namespace ibdem::render
