// Probes that need no gas: trace, relative_height, velocity_histogram (and wall).
#include <algorithm>
#include <cmath>

#include "ibdem/probes/probe.hpp"
#include "ibdem/util/error.hpp"

namespace ibdem {

namespace {

// trace: t,id,x,y[,z],vx,vy[,vz],wx,wy,wz of the chosen particles.
template <int D>
class TraceProbe final : public Probe<D> {
 public:
  using Probe<D>::Probe;
  void open(const std::string& dir) override {
    const auto& ids = this->spec_.ids;
    std::vector<std::string> cols = {"t", "id", "x", "y"};
    if (D == 3) cols.push_back("z");
    cols.insert(cols.end(), {"vx", "vy"});
    if (D == 3) cols.push_back("vz");
    cols.insert(cols.end(), {"wx", "wy", "wz"});
    w_.open(dir + "/" + this->spec_.name + ".csv", cols);
    // Per-id summaries when several particles are traced.
    if (per_id_.empty()) per_id_.assign(ids.size(), std::vector<double>(2 * cols.size(), 0.0));
    cols_ = cols;
  }
  void sample(double t, const ProbeInput<D>& in) override {
    const Particles<D>& p = in.particles;
    // Particles are re-sorted during a run, so look them up by id each time.
    std::vector<std::int64_t> where(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) where[p.id[i]] = static_cast<std::int64_t>(i);
    for (std::size_t k = 0; k < this->spec_.ids.size(); ++k) {
      const std::int64_t id = this->spec_.ids[k];
      const std::size_t i = where[id];
      std::vector<double> row = {t, static_cast<double>(id)};
      for (int a = 0; a < D; ++a) row.push_back(p.x[i][a]);
      for (int a = 0; a < D; ++a) row.push_back(p.v[i][a]);
      if constexpr (D == 3) {
        for (int a = 0; a < 3; ++a) row.push_back(p.w[i][a]);
      } else {
        row.push_back(0.0);
        row.push_back(0.0);
        row.push_back(p.w[i]);
      }
      w_.row(row);
      auto& acc = per_id_[k];  // last, sum of each column
      for (std::size_t c = 0; c < row.size(); ++c) {
        acc[2 * c] = row[c];
        acc[2 * c + 1] += row[c];
      }
      ++samples_;
    }
  }
  void flush() override { w_.flush(); }
  void save_state(StateWriter& w, const std::string& at) const override {
    w_.save_state(w, at);
    std::vector<double> acc;
    for (const auto& a : per_id_) acc.insert(acc.end(), a.begin(), a.end());
    w.array(at + "per_id", acc);
    w.integer(at + "samples", static_cast<std::int64_t>(samples_));
  }
  void load_state(const StateReader& r, const std::string& at) override {
    w_.load_state(r, at);
    std::vector<double> acc;
    const std::size_t n = this->spec_.ids.size();
    r.array(at + "per_id", acc);
    if (n == 0 || acc.size() % n != 0) r.fail(at + "per_id does not match the traced ids");
    per_id_.assign(n, {});
    for (std::size_t k = 0; k < n; ++k)
      per_id_[k].assign(acc.begin() + k * (acc.size() / n), acc.begin() + (k + 1) * (acc.size() / n));
    samples_ = static_cast<std::size_t>(r.integer(at + "samples"));
  }
  Summary summary() const override {
    Summary s;
    const auto& ids = this->spec_.ids;
    const double n = ids.empty() ? 0 : static_cast<double>(samples_ / ids.size());
    for (std::size_t k = 0; k < ids.size(); ++k)
      for (std::size_t c = 2; c < cols_.size(); ++c) {
        const std::string suffix = ids.size() > 1 ? "_id" + std::to_string(ids[k]) : "";
        s.emplace_back(cols_[c] + "_final" + suffix, n > 0 ? per_id_[k][2 * c] : std::nan(""));
        s.emplace_back(cols_[c] + "_mean" + suffix, n > 0 ? per_id_[k][2 * c + 1] / n : std::nan(""));
      }
    return s;
  }

 private:
  SeriesWriter w_;
  std::vector<std::string> cols_;
  std::vector<std::vector<double>> per_id_;
  std::size_t samples_ = 0;
};

// relative_height: t,dh = mean height of the first material minus the second.
template <int D>
class RelativeHeightProbe final : public Probe<D> {
 public:
  RelativeHeightProbe(const ProbeSpec& s, int vertical) : Probe<D>(s), axis_(vertical) {}
  void open(const std::string& dir) override { w_.open(dir + "/" + this->spec_.name + ".csv", {"t", "dh"}); }
  void sample(double t, const ProbeInput<D>& in) override {
    const Particles<D>& p = in.particles;
    double sum[2] = {0, 0};
    std::size_t n[2] = {0, 0};
    for (std::size_t i = 0; i < p.size(); ++i)
      for (int k = 0; k < 2; ++k)
        if (p.material[i] == this->spec_.materials[k]) {
          sum[k] += p.x[i][axis_];
          ++n[k];
        }
    const double dh = (n[0] && n[1]) ? sum[0] / n[0] - sum[1] / n[1] : std::nan("");
    w_.row({t, dh});
  }
  void flush() override { w_.flush(); }
  void save_state(StateWriter& w, const std::string& at) const override { w_.save_state(w, at); }
  void load_state(const StateReader& r, const std::string& at) override { w_.load_state(r, at); }
  Summary summary() const override { return w_.summary(); }

 private:
  int axis_;
  SeriesWriter w_;
};

// velocity_histogram: number fraction of particles against their
// time-averaged velocity (a component, or the speed |v|) over the samples
// from `from` to `to` (the paper's Fig. 14); written when the run ends.
template <int D>
class VelocityHistogramProbe final : public Probe<D> {
 public:
  using Probe<D>::Probe;
  void open(const std::string& dir) override { path_ = dir + "/" + this->spec_.name + ".csv"; }
  void sample(double t, const ProbeInput<D>& in) override {
    const Particles<D>& p = in.particles;
    if (t < this->spec_.from - in.time_tolerance || t > this->spec_.to + in.time_tolerance) return;
    if (sum_.empty()) sum_.assign(p.size(), 0.0);
    const int axis = this->spec_.component;  // -1: the speed
    for (std::size_t i = 0; i < p.size(); ++i) sum_[p.id[i]] += axis >= 0 ? p.v[i][axis] : norm(p.v[i]);
    ++samples_;
  }
  void finish(double, const ProbeInput<D>&) override {
    std::ofstream out(path_);
    if (!out) throw RunError(path_ + ": cannot write the probe file");
    out << "bin_lower,bin_upper,fraction\n";
    if (samples_ == 0) return;
    const double bw = this->spec_.bin_width;
    std::vector<double> avg(sum_.size());
    for (std::size_t i = 0; i < sum_.size(); ++i) avg[i] = sum_[i] / samples_;
    const double lo = std::floor(*std::min_element(avg.begin(), avg.end()) / bw) * bw;
    const double hi = *std::max_element(avg.begin(), avg.end());
    const std::size_t nb = static_cast<std::size_t>(std::floor((hi - lo) / bw)) + 1;
    std::vector<double> count(nb, 0.0);
    double mean = 0;
    for (double a : avg) {
      count[std::min(nb - 1, static_cast<std::size_t>((a - lo) / bw))] += 1;
      mean += a;
    }
    mean /= avg.size();
    std::size_t mode = 0;
    out.precision(12);
    for (std::size_t b = 0; b < nb; ++b) {
      out << lo + b * bw << "," << lo + (b + 1) * bw << "," << count[b] / avg.size() << "\n";
      if (count[b] > count[mode]) mode = b;
    }
    summary_ = {{"mean", mean}, {"mode_bin_lower", lo + mode * bw}, {"mode_fraction", count[mode] / avg.size()},
                {"samples", static_cast<double>(samples_)}};
  }
  Summary summary() const override { return summary_; }
  void save_state(StateWriter& w, const std::string& at) const override {
    w.array(at + "velocity_sum", sum_);
    w.integer(at + "samples", static_cast<std::int64_t>(samples_));
  }
  void load_state(const StateReader& r, const std::string& at) override {
    r.array(at + "velocity_sum", sum_);
    samples_ = static_cast<std::size_t>(r.integer(at + "samples"));
  }

 private:
  std::string path_;
  std::vector<double> sum_;
  std::size_t samples_ = 0;
  Summary summary_;
};

}  // namespace

template <int D>
std::vector<std::unique_ptr<Probe<D>>> make_particle_probes(const Scene& s, std::size_t n) {
  std::vector<std::unique_ptr<Probe<D>>> out;
  for (const auto& ps : s.probes) {
    if (ps.kind == ProbeKind::Trace) {
      for (auto id : ps.ids)
        if (id < 0 || static_cast<std::size_t>(id) >= n)
          throw InputError(s.file + ": [[probes]] \"" + ps.name + "\" ids: particle id " + std::to_string(id) +
                           " does not exist; ids run from 0 to " + std::to_string(n - 1));
      out.push_back(std::make_unique<TraceProbe<D>>(ps));
    } else if (ps.kind == ProbeKind::RelativeHeight) {
      out.push_back(std::make_unique<RelativeHeightProbe<D>>(ps, s.vertical_axis()));
    } else if (ps.kind == ProbeKind::VelocityHistogram) {
      out.push_back(std::make_unique<VelocityHistogramProbe<D>>(ps));
    } else if (ps.kind == ProbeKind::Wall) {
      out.push_back(make_wall_probe<D>(ps));
    }
  }
  return out;
}

template std::vector<std::unique_ptr<Probe<2>>> make_particle_probes<2>(const Scene&, std::size_t);
template std::vector<std::unique_ptr<Probe<3>>> make_particle_probes<3>(const Scene&, std::size_t);

}  // namespace ibdem
