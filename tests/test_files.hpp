#pragma once
// Files of the tests that run the binary: a fresh folder per case under the
// system's temporary directory, reading a file whole, a number of a report.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace ibdem::test {

// <tmp>/ibdem_<suite>_<pid>/<name>, emptied; its parent exists, it does not.
// The folders a suite's earlier runs left (kept for a look after a failure)
// go once the next run of the suite starts: those of processes no longer
// alive (each run of the suite wrote up to ~1 GB of frames and checkpoints).
inline std::string fresh_dir(const std::string& suite, const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path tmp = fs::temp_directory_path(), mine = tmp / ("ibdem_" + suite + "_" + std::to_string(getpid()));
  static std::set<std::string> swept;  // once per suite and process
  if (swept.insert(suite).second) {
    std::error_code ec;
    const std::string prefix = "ibdem_" + suite + "_";
    std::vector<fs::path> gone;
    for (const auto& e : fs::directory_iterator(tmp, ec)) {
      const std::string leaf = e.path().filename().string();
      if (leaf.rfind(prefix, 0) != 0 || leaf.size() == prefix.size() ||
          leaf.find_first_not_of("0123456789", prefix.size()) != std::string::npos)
        continue;
      const long pid = std::strtol(leaf.c_str() + prefix.size(), nullptr, 10);
      if (pid != getpid() && !fs::exists("/proc/" + std::to_string(pid))) gone.push_back(e.path());
    }
    for (const auto& g : gone) fs::remove_all(g, ec);
  }
  const fs::path d = mine / name;
  fs::remove_all(d);
  fs::create_directories(d.parent_path());
  return d.string();
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A number of report.json text ("key": value), the first occurrence; null
// and nan read as NaN; a missing key throws (the test fails saying which).
inline double report_number(const std::string& report, const std::string& key) {
  std::smatch m;
  const std::regex re("\"" + key + "\": ([-+0-9.eE]+|null|nan)");
  if (!std::regex_search(report, m, re)) throw std::runtime_error("report.json has no number \"" + key + "\"");
  return std::strtod(m[1].str().c_str(), nullptr);
}

}  // namespace ibdem::test
