// `ibdem study`: error against run time (interface.md "Command line",
// docs/accuracy.md). Each value of the varied key is a `--set KEY=VALUE` of
// its own run; the chosen probe summary of every run is compared with the
// reference and the error is fitted against the resolution and the cost.
#include "ibdem/app/study.hpp"
#include "ibdem/app/run_folder.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <set>
#include <sstream>

#include "ibdem/app/run.hpp"
#include "ibdem/io/json.hpp"
#include "ibdem/scene/loader.hpp"
#include "ibdem/util/error.hpp"

namespace ibdem {

namespace fs = std::filesystem;

namespace {

std::string leaf_name(const std::string& key) {
  std::string leaf;
  std::size_t start = 0;
  while (true) {
    const auto dot = key.find('.', start);
    const std::string seg = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!seg.empty() && seg.find_first_not_of("0123456789") != std::string::npos) leaf = seg;
    if (dot == std::string::npos) return leaf;
    start = dot + 1;
  }
}

// The numbers of a TOML value: a number, or an array of numbers; empty
// when it is neither.
std::vector<double> numbers_of(const std::string& value) {
  toml::table t;
  try {
    t = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    return {};
  }
  const toml::node* n = t.get("v");
  if (!n) return {};
  if (n->is_number()) return {n->value<double>().value()};
  std::vector<double> out;
  if (const toml::array* a = n->as_array()) {
    for (const auto& e : *a) {
      if (!e.is_number()) return {};
      out.push_back(e.value<double>().value());
    }
  }
  return out;
}

std::string fmt(double v, int precision = 6) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream s;
  s << std::setprecision(precision) << v;
  return s.str();
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

std::string csv_number(double v) {
  if (!std::isfinite(v)) return "";
  std::ostringstream s;
  s << std::setprecision(10) << v;
  return s.str();
}

}  // namespace

std::vector<std::string> split_study_values(const std::string& list, const std::string& option) {
  std::vector<std::string> out;
  std::string cur;
  int depth = 0;
  char quote = 0;
  auto push = [&]() {
    const auto b = cur.find_first_not_of(" \t"), e = cur.find_last_not_of(" \t");
    const std::string v = b == std::string::npos ? "" : cur.substr(b, e - b + 1);
    if (v.empty())
      throw InputError(option + " " + list + ": an empty value; give the values separated by commas, e.g. "
                       "dem.rayleigh_fraction=0.4,0.2,0.1 or gas.cells=[20,30],[40,60]");
    out.push_back(v);
    cur.clear();
  };
  for (char c : list) {
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[' || c == '{') {
      ++depth;
    } else if (c == ']' || c == '}') {
      if (--depth < 0) break;
    } else if (c == ',' && depth == 0) {
      push();
      continue;
    }
    cur += c;
  }
  if (depth != 0 || quote)
    throw InputError(option + " " + list + ": unbalanced " + (quote ? "quotes" : "brackets") +
                     "; arrays are written [a,b] and separated by commas: [20,30],[40,60]");
  push();
  return out;
}

int refinement_direction(const std::string& key) {
  static const std::set<std::string> larger = {"cells", "segments", "tessellation"};
  static const std::set<std::string> smaller = {"time_step", "rayleigh_fraction", "tolerance", "skin"};
  const std::string leaf = leaf_name(key);
  if (larger.count(leaf)) return +1;
  if (smaller.count(leaf)) return -1;
  return 0;
}

std::optional<double> study_h(const std::string& key, const std::string& value, const std::vector<std::string>& all) {
  const std::vector<double> v = numbers_of(value);
  if (v.empty()) return std::nullopt;
  for (double x : v)
    if (!(x > 0) || !std::isfinite(x)) return std::nullopt;
  const int dir = refinement_direction(key);
  if (v.size() == 1) return dir > 0 ? 1.0 / v[0] : v[0];
  if (dir <= 0) return std::nullopt;  // an array of what?
  // Counts per axis: the mean of 1/n over the axes that change.
  std::vector<bool> varies(v.size(), false);
  for (const auto& other : all) {
    const std::vector<double> w = numbers_of(other);
    for (std::size_t a = 0; a < v.size() && a < w.size(); ++a) varies[a] = varies[a] || w[a] != v[a];
  }
  if (std::none_of(varies.begin(), varies.end(), [](bool b) { return b; })) varies.assign(v.size(), true);
  double sum = 0;
  int n = 0;
  for (std::size_t a = 0; a < v.size(); ++a)
    if (varies[a]) sum += 1.0 / v[a], ++n;
  return sum / n;
}

std::size_t finest_value(const std::string& key, const std::vector<std::string>& values, const std::string& finest,
                         std::string* how) {
  if (finest == "first" || finest == "last") {
    if (how) *how = "--finest " + finest;
    return finest == "first" ? 0 : values.size() - 1;
  }
  if (!finest.empty()) throw InputError("study: --finest " + finest + ": expected first or last");
  const int dir = refinement_direction(key);
  if (dir == 0)
    throw InputError("study: --vary " + key + ": ibdem cannot tell which value of '" + leaf_name(key) +
                     "' is the most refined (it knows cells, segments, tessellation: larger is finer; time_step, "
                     "rayleigh_fraction, tolerance, skin: smaller is finer); give --reference X, or --finest "
                     "first|last");
  std::size_t best = 0;
  double best_h = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const auto h = study_h(key, values[i], values);
    if (!h)
      throw InputError("study: --vary " + key + ": the value " + values[i] + " is not a positive number" +
                       (dir > 0 ? " (or array of counts)" : "") +
                       ", so the most refined run cannot be told; give --reference X or --finest first|last");
    if (i == 0 || *h < best_h) best = i, best_h = *h;
  }
  if (how)
    *how = dir > 0 ? "the largest " + leaf_name(key) + " (larger is finer)"
                   : "the smallest " + leaf_name(key) + " (smaller is finer)";
  return best;
}

std::string value_slug(const std::string& value) {
  std::string s;
  bool in_array = false;
  for (char c : value) {
    if (c == '[') { in_array = true; continue; }
    if (c == ']' || c == '"' || c == '\'' || c == ' ' || c == '\t') continue;
    if (c == ',' && in_array) { s += 'x'; continue; }
    const bool ok = std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+' || c == '_';
    s += ok ? c : '_';
  }
  if (s.empty()) s = "value";
  return s.size() > 60 ? s.substr(0, 60) : s;
}

std::optional<double> log_log_slope(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<double> lx, ly;
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i)
    if (x[i] > 0 && y[i] > 0 && std::isfinite(x[i]) && std::isfinite(y[i])) {
      lx.push_back(std::log(x[i]));
      ly.push_back(std::log(y[i]));
    }
  if (lx.size() < 2) return std::nullopt;
  const double n = static_cast<double>(lx.size());
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < lx.size(); ++i) mx += lx[i] / n, my += ly[i] / n;
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < lx.size(); ++i) {
    sxx += (lx[i] - mx) * (lx[i] - mx);
    sxy += (lx[i] - mx) * (ly[i] - my);
  }
  if (!(sxx > 0)) return std::nullopt;
  return sxy / sxx;
}

StudyResult run_study(const StudyOptions& o, std::ostream& log) {
  if (o.key.empty()) throw InputError("study: --vary KEY=V1,V2,... is required");
  if (o.values.size() < 2)
    throw InputError("study: --vary " + o.key + "=...: a study needs at least two values, separated by commas");
  {
    std::set<std::string> seen;
    for (const auto& v : o.values)
      if (!seen.insert(v).second) throw InputError("study: --vary " + o.key + ": the value " + v + " is given twice");
  }
  const auto dot = o.metric.find('.');
  if (o.metric.empty() || dot == std::string::npos || dot == 0 || dot + 1 == o.metric.size())
    throw InputError("study: --metric " + o.metric + ": expected PROBE.VALUE, a key of a probe's summary in "
                     "report.json, e.g. bounce.vy_final or drop.dp_mean");
  const std::string probe = o.metric.substr(0, dot), summary_key = o.metric.substr(dot + 1);

  // Every scene first: a bad value stops the study before anything runs.
  std::vector<Scene> scenes;
  for (std::size_t i = 0; i < o.values.size(); ++i) {
    std::vector<std::string> ov = o.overrides;
    ov.push_back(o.key + "=" + o.values[i]);
    try {
      scenes.push_back(load_scene(o.scene, ov));
    } catch (const InputError& e) {
      throw InputError("study: --vary " + o.key + ", value " + std::to_string(i + 1) + " (" + o.values[i] +
                       "): " + e.what());
    }
  }
  {
    const Scene& s = scenes.front();
    bool known = false;
    std::string names;
    for (const auto& p : s.probes) {
      known = known || p.name == probe;
      names += (names.empty() ? "" : ", ") + p.name + " (" + probe_kind(p.kind).name + ")";
    }
    if (!known)
      throw InputError("study: --metric " + o.metric + ": " + o.scene + " has no probe named '" + probe +
                       "'; its probes are: " + (names.empty() ? "none (add a [[probes]] table)" : names));
  }

  StudyResult res;
  res.scene = o.scene;
  res.key = o.key;
  res.metric = o.metric;
  std::optional<std::size_t> ref_index;
  if (o.reference) {
    res.reference = *o.reference;
    res.reference_from = "--reference";
    res.refinement = "--reference " + fmt(*o.reference, 10);
    if (!o.finest.empty()) finest_value(o.key, o.values, o.finest);  // checks the word
  } else {
    ref_index = finest_value(o.key, o.values, o.finest, &res.refinement);
    res.reference_from = o.values[*ref_index];
  }
  std::string key_slug = value_slug(o.key);
  res.out_dir = !o.out_dir.empty() ? o.out_dir
                                   : (fs::path("runs") / (scenes.front().name + "_study_" + key_slug)).string();
  fs::create_directories(res.out_dir);

  const int width = static_cast<int>(std::to_string(o.values.size()).size());
  for (std::size_t i = 0; i < o.values.size(); ++i) {
    StudyRun r;
    r.value = o.values[i];
    r.slug = value_slug(r.value);
    char num[16];
    std::snprintf(num, sizeof num, "%0*zu", width, i + 1);
    r.dir = (fs::path(res.out_dir) / (std::string(num) + "_" + r.slug)).string();
    r.h = study_h(o.key, r.value, o.values).value_or(std::nan(""));
    r.reference = ref_index && *ref_index == i;
    r.metric = r.error = r.relative_error = std::nan("");
    res.runs.push_back(r);
  }

  log << "ibdem study: " << o.scene << ", " << o.values.size() << " runs of " << o.key << ", metric " << o.metric
      << "; reference: " << (o.reference ? fmt(*o.reference, 10) + " (--reference)" : "the run at " + res.reference_from +
                                                                                     ", " + res.refinement)
      << "\n";
  bool interrupted = false;
  for (std::size_t i = 0; i < res.runs.size(); ++i) {
    StudyRun& r = res.runs[i];
    RunOptions ro;
    ro.out_dir = r.dir;
    ro.end_time = o.end_time;
    ro.threads = o.threads;
    ro.quiet = o.quiet;
    ro.overwrite = true;  // the study's own folders: a study run again replaces its runs, and says so
    log << "ibdem study: run " << i + 1 << "/" << res.runs.size() << ": " << o.key << " = " << r.value << " -> "
        << r.dir << (earlier_run_outputs(r.dir).empty() ? "" : " (replacing the earlier run there)") << "\n"
        << std::flush;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      const RunResult rr = run_scene(scenes[i], ro);
      r.status = rr.status;
      r.message = rr.message;
      r.wall_seconds = rr.wall_seconds;
      r.dem_steps = rr.dem_steps;
      r.gas_steps = rr.gas_steps;
      if (rr.status == "interrupted") interrupted = true;
      if (rr.status == "completed") {
        const std::vector<std::pair<std::string, double>>* summary = nullptr;
        for (const auto& [name, sm] : rr.probes)
          if (name == probe) summary = &sm;
        if (!summary) throw InputError("study: --metric " + o.metric + ": the run wrote no summary of " + probe);
        bool found = false;
        std::string keys;
        for (const auto& [k, v] : *summary) {
          keys += (keys.empty() ? "" : ", ") + k;
          if (k == summary_key) r.metric = v, found = true;
        }
        if (!found)
          throw InputError("study: --metric " + o.metric + ": probe " + probe + " has no summary value '" +
                           summary_key + "'; its summary (report.json \"probes\") has: " + keys);
        r.ok = std::isfinite(r.metric);
        if (!r.ok) {
          r.status = "failed";
          r.message = "the metric is not finite (" + fmt(r.metric) + ")";
        }
      }
    } catch (const InputError& e) {
      if (std::string(e.what()).rfind("study: --metric", 0) == 0) throw;
      r.status = "refused";
      r.message = e.what();
    } catch (const Interrupted& e) {
      r.status = "interrupted";
      r.message = e.what();
      interrupted = true;
    } catch (const std::exception& e) {
      r.status = "failed";
      r.message = e.what();
    }
    if (r.wall_seconds == 0) r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    log << "ibdem study: run " << i + 1 << " " << r.status;
    if (r.ok) log << ", " << o.metric << " = " << fmt(r.metric, 10);
    log << ", " << fmt(r.wall_seconds, 3) << " s";
    if (!r.message.empty()) log << ": " << r.message;
    log << "\n" << std::flush;
    if (interrupted) break;
  }

  // Errors against the reference.
  bool have_reference = true;
  if (ref_index) {
    const StudyRun& rr = res.runs[*ref_index];
    have_reference = rr.ok;
    if (rr.ok) res.reference = rr.metric;
  }
  std::vector<double> hs, walls, errs;
  for (auto& r : res.runs) {
    if (!r.ok || !have_reference) continue;
    r.error = std::abs(r.metric - res.reference);
    r.relative_error = res.reference != 0 ? r.error / std::abs(res.reference) : std::nan("");
    if (r.reference || !(r.error > 0)) continue;
    hs.push_back(r.h);
    walls.push_back(r.wall_seconds);
    errs.push_back(r.error);
  }
  res.fitted = static_cast<int>(errs.size());
  res.order_h = log_log_slope(hs, errs);
  res.order_wall = log_log_slope(walls, errs);

  // study.csv
  res.csv = (fs::path(res.out_dir) / "study.csv").string();
  {
    std::ofstream csv(res.csv);
    csv << "value,metric,error,relative_error,wall_seconds,dem_steps,gas_steps,h,status,reference,dir\n";
    for (const auto& r : res.runs) {
      const bool ran = !r.status.empty();
      csv << csv_field(r.value) << "," << csv_number(r.metric) << "," << csv_number(r.error) << ","
          << csv_number(r.relative_error) << "," << (ran ? csv_number(r.wall_seconds) : "") << ","
          << (ran ? std::to_string(r.dem_steps) : "") << "," << (ran ? std::to_string(r.gas_steps) : "") << ","
          << csv_number(r.h) << "," << (ran ? r.status : "not run") << "," << (r.reference ? 1 : 0) << ","
          << csv_field(r.dir) << "\n";
    }
    if (!csv) throw RunError(res.csv + ": cannot write the study table");
  }
  // study.json: the same with the reference and the fits.
  {
    std::vector<std::string> runs;
    for (const auto& r : res.runs) {
      Json::Object j;
      j.str("value", r.value).str("dir", r.dir).str("status", r.status.empty() ? "not run" : r.status)
          .num("metric", r.metric).num("error", r.error).num("relative_error", r.relative_error)
          .num("wall_seconds", r.wall_seconds).integer("dem_steps", static_cast<std::int64_t>(r.dem_steps))
          .integer("gas_steps", static_cast<std::int64_t>(r.gas_steps)).num("h", r.h)
          .add("reference", r.reference ? "true" : "false");
      if (!r.message.empty()) j.str("message", r.message);
      runs.push_back(j.dump(4));
    }
    Json::Object j;
    j.str("scene", res.scene).str("key", res.key).str("metric", res.metric).num("reference", have_reference ? res.reference : std::nan(""))
        .str("reference_from", res.reference_from).str("refinement", res.refinement)
        .num("order_h", res.order_h.value_or(std::nan(""))).num("order_wall", res.order_wall.value_or(std::nan("")))
        .integer("fitted_runs", res.fitted).add("runs", Json::array(runs));
    std::ofstream(fs::path(res.out_dir) / "study.json") << j.dump() << "\n";
  }

  // The table.
  log << "\nstudy of " << o.key << " in " << o.scene << ": metric " << o.metric << ", reference "
      << (have_reference ? fmt(res.reference, 10) : std::string("unknown (the reference run failed)")) << " ("
      << (o.reference ? "--reference" : "the run at " + res.reference_from + ", " + res.refinement) << ")\n";
  log << std::left << std::setw(4) << "n" << std::setw(18) << "value" << std::setw(18) << "metric" << std::setw(12)
      << "error" << std::setw(12) << "rel. error" << std::setw(10) << "wall s" << std::setw(12) << "DEM steps"
      << std::setw(11) << "gas steps" << "status\n";
  for (std::size_t i = 0; i < res.runs.size(); ++i) {
    const StudyRun& r = res.runs[i];
    log << std::left << std::setw(4) << i + 1 << std::setw(18) << r.value << std::setw(18) << fmt(r.metric, 10)
        << std::setw(12) << fmt(r.error, 4) << std::setw(12) << fmt(r.relative_error, 4) << std::setw(10)
        << (r.status.empty() ? "-" : fmt(r.wall_seconds, 3)) << std::setw(12) << (r.status.empty() ? "-" : std::to_string(r.dem_steps))
        << std::setw(11) << (r.status.empty() ? "-" : std::to_string(r.gas_steps))
        << (r.status.empty() ? "not run" : r.status) << (r.reference ? " (reference)" : "") << "\n";
  }
  const int dir = refinement_direction(o.key);
  const std::string h_is = dir > 0 ? "h = 1/" + leaf_name(o.key) + (o.values.front().find('[') != std::string::npos
                                                                         ? " (mean over the axes that change)" : "")
                                   : "h = the value of " + leaf_name(o.key);
  if (res.order_h)
    log << "observed order: error ~ h^" << fmt(*res.order_h, 3) << " (" << h_is << "; least squares over " << res.fitted
        << " runs)\n";
  else
    log << "observed order: not enough runs with a nonzero error and a numeric h (" << res.fitted << " fitted)\n";
  if (res.order_wall)
    log << "against wall time: error ~ wall_seconds^" << fmt(*res.order_wall, 3) << "\n";
  log << "wrote " << res.csv;

  const bool any_ok = std::any_of(res.runs.begin(), res.runs.end(), [](const StudyRun& r) { return r.ok; });
  if (o.plot && any_ok && have_reference && res.fitted > 0) {
    res.png = (fs::path(res.out_dir) / "study.png").string();
    o.plot(res, res.png);
    log << " and " << res.png;
  }
  log << "\n";
  res.exit_code = interrupted ? kExitInterrupted : (!any_ok || !have_reference) ? kExitRunFailed : kExitDone;
  if (!any_ok) log << "ibdem study: every run failed\n";
  else if (!have_reference) log << "ibdem study: the reference run failed, so no error can be computed\n";
  if (interrupted) log << "ibdem study: interrupted; the runs so far are in " << res.csv << "\n";
  return res;
}

}  // namespace ibdem
