#pragma once
// Files of the tests that run the binary: a fresh folder per case under the
// system's temporary directory, reading a file whole, a number of a report.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>

namespace ibdem::test {

// <tmp>/ibdem_<suite>_<pid>/<name>, emptied; its parent exists, it does not.
inline std::string fresh_dir(const std::string& suite, const std::string& name) {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() / ("ibdem_" + suite + "_" + std::to_string(getpid())) / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d.parent_path());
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
