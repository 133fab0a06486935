// Probe CSV files and the probe list of a run folder (probe_csv.hpp).
#include "ibdem/render/probe_csv.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

#include "ibdem/util/error.hpp"

namespace ibdem::render {

namespace fs = std::filesystem;

int ProbeTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return static_cast<int>(i);
  return -1;
}

namespace {

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

std::vector<std::string> split_cells(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    cells.push_back(trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return cells;
}

}  // namespace

ProbeTable read_probe_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("plot: " + path + ": cannot read the probe file");
  ProbeTable t;
  t.path = path;
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (trim(line).empty()) continue;
    std::vector<std::string> cells = split_cells(line);
    if (t.columns.empty()) {
      for (const auto& c : cells)
        if (c.empty())
          throw InputError("plot: " + path + ":" + std::to_string(n) + ": the header has an empty column name");
      t.columns = std::move(cells);
      continue;
    }
    if (cells.size() != t.columns.size())
      throw InputError("plot: " + path + ":" + std::to_string(n) + ": " + std::to_string(cells.size()) +
                       " values, expected " + std::to_string(t.columns.size()) + " (one per header column)");
    std::vector<double> row(cells.size());
    for (std::size_t i = 0; i < cells.size(); ++i) {
      char* end = nullptr;
      row[i] = std::strtod(cells[i].c_str(), &end);
      if (cells[i].empty() || *end != '\0')
        throw InputError("plot: " + path + ":" + std::to_string(n) + ": column " + t.columns[i] + ": '" + cells[i] +
                         "' is not a number");
    }
    t.rows.push_back(std::move(row));
  }
  if (t.columns.empty()) throw InputError("plot: " + path + ": empty file (expected a header line)");
  return t;
}

std::vector<ProbeEntry> list_run_probes(const std::string& dir) {
  if (!fs::is_directory(dir)) throw InputError("plot: " + dir + ": no such run folder");
  std::vector<ProbeEntry> out;
  std::set<std::string> seen;
  const fs::path scene = fs::path(dir) / "scene.resolved.toml";
  if (fs::is_regular_file(scene)) {
    toml::table root;
    try {
      root = toml::parse_file(scene.string());
    } catch (const toml::parse_error& e) {
      throw InputError("plot: " + scene.string() + ":" + std::to_string(e.source().begin.line) + ": " +
                       std::string(e.description()));
    }
    if (const toml::array* probes = root["probes"].as_array()) {
      for (const auto& node : *probes) {
        const toml::table* p = node.as_table();
        if (!p) continue;
        ProbeEntry e;
        e.name = (*p)["name"].value_or(std::string());
        e.type = (*p)["type"].value_or(std::string());
        e.component = (*p)["component"].value_or(std::string("magnitude"));
        e.split = (*p)["split"].value_or(std::string("top_bottom"));
        if (e.name.empty() || !seen.insert(e.name).second) continue;
        out.push_back(std::move(e));
      }
    }
  }
  std::vector<std::string> extra;
  const fs::path probes = fs::path(dir) / "probes";
  if (fs::is_directory(probes))
    for (const auto& f : fs::directory_iterator(probes))
      if (f.is_regular_file() && f.path().extension() == ".csv" && !seen.count(f.path().stem().string()))
        extra.push_back(f.path().stem().string());
  std::sort(extra.begin(), extra.end());
  for (auto& name : extra) out.push_back({name, "", "", ""});
  return out;
}

}  // namespace ibdem::render
