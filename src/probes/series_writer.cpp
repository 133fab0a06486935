#include <iomanip>

#include "ibdem/probes/probe.hpp"
#include "ibdem/util/error.hpp"

namespace ibdem {

void SeriesWriter::open(const std::string& path, std::vector<std::string> columns) {
  out_.open(path);
  if (!out_) throw RunError(path + ": cannot write the probe file");
  cols_ = std::move(columns);
  for (std::size_t i = 0; i < cols_.size(); ++i) out_ << (i ? "," : "") << cols_[i];
  out_ << "\n" << std::setprecision(12);
  last_.assign(cols_.size(), 0.0);
  sum_.assign(cols_.size(), 0.0);
}

void SeriesWriter::row(const std::vector<double>& v) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    out_ << (i ? "," : "") << v[i];
    last_[i] = v[i];
    sum_[i] += v[i];
  }
  out_ << "\n";
  ++rows_;
}

Summary SeriesWriter::summary(const std::string& suffix) const {
  Summary s;
  for (std::size_t i = 0; i < cols_.size(); ++i) {
    if (cols_[i] == "t") continue;
    s.emplace_back(cols_[i] + "_final" + suffix, rows_ ? last_[i] : std::nan(""));
    s.emplace_back(cols_[i] + "_mean" + suffix, rows_ ? sum_[i] / rows_ : std::nan(""));
  }
  return s;
}

}  // namespace ibdem
