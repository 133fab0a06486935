#include <iomanip>
#include <string>

#include "ibdem/probes/probe.hpp"
#include "ibdem/util/error.hpp"

namespace ibdem {

void keep_first_lines(const std::string& path, std::size_t n) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": missing; the checkpoint expects its first " + std::to_string(n) + " lines");
  std::string text, line;
  std::size_t k = 0;
  while (k < n && std::getline(in, line)) {
    text += line;
    text += '\n';
    ++k;
  }
  if (k < n)
    throw InputError(path + ": has " + std::to_string(k) + " lines where the checkpoint expects at least " +
                     std::to_string(n) + " (was it edited?)");
  in.close();
  std::ofstream out(path, std::ios::trunc);
  out << text;
  if (!out) throw RunError(path + ": cannot rewrite it" + os_reason());
}

void SeriesWriter::open(const std::string& path, std::vector<std::string> columns) {
  cols_ = std::move(columns);
  path_ = path;
  if (resumed_) {
    keep_first_lines(path, rows_ + 1);
    out_.open(path, std::ios::app);
    if (!out_) throw RunError(path + ": cannot write the probe file" + os_reason());
    out_ << std::setprecision(12);
    if (last_.size() != cols_.size()) throw InputError(path + ": the checkpoint has another column count");
    return;
  }
  out_.open(path);
  if (!out_) throw RunError(path + ": cannot write the probe file" + os_reason());
  for (std::size_t i = 0; i < cols_.size(); ++i) out_ << (i ? "," : "") << cols_[i];
  out_ << "\n" << std::setprecision(12);
  last_.assign(cols_.size(), 0.0);
  sum_.assign(cols_.size(), 0.0);
}

void SeriesWriter::save_state(StateWriter& w, const std::string& at) const {
  w.integer(at + "rows", static_cast<std::int64_t>(rows_));
  w.array(at + "last", last_);
  w.array(at + "sum", sum_);
}

void SeriesWriter::load_state(const StateReader& r, const std::string& at) {
  rows_ = static_cast<std::size_t>(r.integer(at + "rows"));
  r.array(at + "last", last_);
  r.array(at + "sum", sum_, last_.size());
  resumed_ = true;
}

void SeriesWriter::row(const std::vector<double>& v) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    out_ << (i ? "," : "") << v[i];
    last_[i] = v[i];
    sum_[i] += v[i];
  }
  out_ << "\n";
  ++rows_;
  if (!out_) throw RunError(path_ + ": cannot write the probe file" + os_reason());
}

void SeriesWriter::flush() {
  errno = 0;
  out_.flush();
  if (!out_) throw RunError(path_ + ": cannot write the probe file" + os_reason());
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
