// The quick variants of the paper's scenes (scenes/quick/, issue 6): each
// keeps its full scene's physics (only the keys listed below may differ,
// checked on the resolved scenes), runs to completion, writes the probes
// its analysis needs with sane values, and renders. Vacuum builds no gas.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <unistd.h>

#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include "csv_data.hpp"
#include "ibdem/scene/loader.hpp"
#include "ibdem_command.hpp"
#include "test_files.hpp"

namespace fs = std::filesystem;

namespace {

using ibdem::test::slurp;

std::string fresh_dir(const std::string& name) { return ibdem::test::fresh_dir("quick", name); }

const fs::path kScenes = fs::path(IBDEM_SOURCE_DIR) / "scenes";

// "table.key" -> value for every line of a resolved scene; arrays of
// tables numbered ([[probes]] #2 -> probes#2).
std::map<std::string, std::string> keyed(const std::string& resolved) {
  std::map<std::string, std::string> out;
  std::map<std::string, int> seen;
  std::istringstream in(resolved);
  std::string line, table;
  while (std::getline(in, line)) {
    const auto b = line.find_first_not_of(' ');
    if (b == std::string::npos || line[b] == '#') continue;
    line = line.substr(b);
    if (line.rfind("[[", 0) == 0) {
      const std::string name = line.substr(2, line.find("]]") - 2);
      table = name + "#" + std::to_string(++seen[name]);
    } else if (line[0] == '[') {
      std::string name = line.substr(1, line.find(']') - 1);
      // A sub-table of an array entry ([bodies.motion] after [[bodies]]).
      const auto dot = name.find('.');
      if (dot != std::string::npos && seen.count(name.substr(0, dot)))
        name = name.substr(0, dot) + "#" + std::to_string(seen[name.substr(0, dot)]) + name.substr(dot);
      table = name;
    } else if (const auto eq = line.find(" = "); eq != std::string::npos) {
      out[table + "." + line.substr(0, eq)] = line.substr(eq + 3);
    }
  }
  return out;
}

// The keys a quick variant may change: its name and length, how many
// particles start where, how often it writes, when averaging starts, and
// the relative path of a surface (checked to resolve to the same file).
bool may_differ(const std::string& key) {
  for (const char* k : {"scene.name", "scene.end_time", "output.interval", "output.checkpoint_interval"})
    if (key == k) return true;
  static const std::set<std::string> fields = {"count", "insert", "settle", "from", "surface"};
  const bool entry = key.rfind("particles#", 0) == 0 || key.rfind("probes#", 0) == 0 || key.rfind("bodies#", 0) == 0;
  std::istringstream parts(key);
  std::string part;
  std::getline(parts, part, '.');  // the table entry
  if (!entry || !std::getline(parts, part, '.')) return false;
  return fields.count(part) > 0;  // the key, or a key of its inline table (insert.upper)
}

void require_same_physics(const std::string& name) {
  const ibdem::Scene full = ibdem::load_scene((kScenes / (name + ".toml")).string());
  const ibdem::Scene quick = ibdem::load_scene((kScenes / "quick" / (name + "_quick.toml")).string());
  const auto a = keyed(full.resolved_toml), b = keyed(quick.resolved_toml);
  std::set<std::string> keys;
  for (const auto& [k, v] : a) keys.insert(k);
  for (const auto& [k, v] : b) keys.insert(k);
  for (const auto& k : keys) {
    const bool same = a.count(k) && b.count(k) && a.at(k) == b.at(k);
    INFO(name << ": " << k << " full " << (a.count(k) ? a.at(k) : "(none)") << ", quick "
              << (b.count(k) ? b.at(k) : "(none)"));
    CHECK((same || may_differ(k)));
  }
  REQUIRE(full.bodies.size() == quick.bodies.size());
  for (std::size_t i = 0; i < full.bodies.size(); ++i)
    CHECK(fs::weakly_canonical(full.bodies[i].surface) == fs::weakly_canonical(quick.bodies[i].surface));
}

// Runs the quick scene and renders its last frame; returns the run folder.
std::string run_quick(const std::string& name) {
  const std::string out = fresh_dir(name);
  const auto r = run_ibdem("run " + (kScenes / "quick" / (name + "_quick.toml")).string() + " --out " + out +
                           " --quiet --threads 1");
  INFO(r.out);
  REQUIRE(r.code == 0);
  const std::string rep = slurp(fs::path(out) / "report.json");
  CHECK(rep.find("\"status\": \"completed\"") != std::string::npos);
  CHECK(fs::exists(fs::path(out) / "checkpoint.h5"));
  const auto rr = run_ibdem("render " + out);
  INFO(rr.out);
  CHECK(rr.code == 0);
  bool png = false;
  for (const auto& e : fs::directory_iterator(fs::path(out) / "renders")) png = png || e.path().extension() == ".png";
  CHECK(png);
  return out;
}

// Every value of column `col` of a probe file, which must have rows.
std::vector<double> column(const std::string& dir, const std::string& probe, const std::string& col) {
  std::vector<double> v;
  for (const auto& row : ibdem::test::read_csv((fs::path(dir) / "probes" / (probe + ".csv")).string()))
    v.push_back(ibdem::test::num(row, col));
  REQUIRE(!v.empty());
  return v;
}

}  // namespace

TEST_CASE("quick fluidized-bed scenes keep the physics and give the annulus and residence probes", "[quick]") {
  for (const std::string name : {"fluidized_tube_static", "fluidized_tube_oscillating"}) {
    SECTION(name) {
      require_same_physics(name);
      const std::string out = run_quick(name);
      const bool oscillating = name == "fluidized_tube_oscillating";
      for (const char* half : oscillating ? std::vector<const char*>{"left", "right"} : std::vector<const char*>{"top", "bottom"})
        for (double e : column(out, "annulus", half)) {
          CHECK(e >= 0.0);
          CHECK(e <= 1.0);
        }
      const auto I = column(out, "residence", "I");
      CHECK(std::isfinite(I.back()));
      if (oscillating) {  // the tube follows Eq. 30
        const auto t = column(out, "tube", "t"), x = column(out, "tube", "x");
        for (std::size_t k = 0; k < t.size(); ++k)
          CHECK(x[k] - 0.006 == Approx(1e-3 * std::sin(2 * M_PI * 30.0 * t[k])).margin(1e-9));
      }
      CHECK(slurp(fs::path(out) / "report.json").find("\"gas\"") != std::string::npos);
    }
  }
}

TEST_CASE("quick vibrated beds: relative height in air and vacuum; vacuum builds no gas", "[quick]") {
  for (const std::string name : {"vibrated_bed_air", "vibrated_bed_vacuum"}) {
    SECTION(name) {
      require_same_physics(name);
      const std::string out = run_quick(name);
      for (double dh : column(out, "relative_height", "dh")) CHECK(std::isfinite(dh));
      const auto t = column(out, "box", "t"), y = column(out, "box", "y");
      const double y0 = y.front();
      for (std::size_t k = 0; k < t.size(); ++k)  // Eq. 33
        CHECK(y[k] - y0 == Approx(0.9e-3 * std::sin(2 * M_PI * 55.0 * t[k])).margin(1e-9));
      const std::string rep = slurp(fs::path(out) / "report.json");
      const bool vacuum = name == "vibrated_bed_vacuum";
      CHECK((rep.find("\"gas_time_step\": null") != std::string::npos) == vacuum);
      CHECK((rep.find("\"coupling\"") != std::string::npos) == !vacuum);
      CHECK(fs::exists(fs::path(out) / "gas_steps.csv") == !vacuum);
      // Leave out what the scene does not need: in vacuum the report's
      // timings hold no gas phase, and no gas frame is written.
      CHECK((rep.find("\"gas_phases\"") != std::string::npos) == !vacuum);
      CHECK((rep.find("\"gas\": {") != std::string::npos) == !vacuum);
      bool gas_frame = false;
      for (const auto& e : fs::directory_iterator(fs::path(out) / "frames"))
        gas_frame = gas_frame || e.path().filename().string().rfind("gas_", 0) == 0;
      CHECK(gas_frame == !vacuum);
    }
  }
}

TEST_CASE("quick pneumatic conveying: the velocity histogram is the frames' time-averaged velocities, binned",
          "[quick]") {
  // The probe averages each particle's axial velocity over its samples at
  // 1, 2 and 3 ms (from = 1 ms, interval 1 ms); the frames are written at
  // the same steps. Averaged and binned here from the frames, the fraction
  // in every bin must be the probe's (1e-12: the same doubles, summed in
  // another order).
  for (const std::string name : {"pneumatic_conveying_mu005", "pneumatic_conveying_mu03"}) {
    SECTION(name) {
      require_same_physics(name);
      const std::string out = run_quick(name);
      std::map<std::int64_t, double> sum;
      for (int k : {1, 2, 3}) {
        char frame[64];
        std::snprintf(frame, sizeof frame, "frames/particles_%06d.vtu", k);
        vtkNew<vtkXMLUnstructuredGridReader> r;
        r->SetFileName((fs::path(out) / frame).c_str());
        r->Update();
        vtkPointData* pd = r->GetOutput()->GetPointData();
        REQUIRE(pd->GetArray("velocity"));
        for (vtkIdType i = 0; i < r->GetOutput()->GetNumberOfPoints(); ++i)
          sum[static_cast<std::int64_t>(pd->GetArray("id")->GetTuple1(i))] += pd->GetArray("velocity")->GetComponent(i, 0) / 3;
      }
      const auto lower = column(out, "velocity_histogram", "bin_lower"), upper = column(out, "velocity_histogram", "bin_upper");
      const auto fraction = column(out, "velocity_histogram", "fraction");
      double total = 0;
      for (std::size_t b = 0; b < lower.size(); ++b) {
        double n = 0;
        for (const auto& [id, v] : sum) n += v >= lower[b] && (v < upper[b] || b + 1 == lower.size());
        INFO("bin " << lower[b] << " .. " << upper[b]);
        CHECK(fraction[b] == Approx(n / sum.size()).margin(1e-12));
        total += n;
      }
      CHECK(total == sum.size());  // and every particle has a bin
    }
  }
}
