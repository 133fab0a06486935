// What a run does with the work around it, through the real binary: a
// folder holding an earlier run is refused unless --resume or --overwrite
// (which removes only the earlier run's outputs); --out naming a file or
// nothing is refused; per-command help; a write that fails (the file-size
// limit reached, a file where the frames folder must be) ends the run with
// exit 1 naming the file, never with a crash.
#include <catch2/catch.hpp>
#include <filesystem>
#include <sstream>
#include <fstream>
#include <string>

#include "ibdem_command.hpp"
#include "test_files.hpp"

namespace fs = std::filesystem;
using ibdem::test::fresh_dir;
using ibdem::test::slurp;

namespace {

const std::string kScene = std::string(IBDEM_TEST_DATA) + "/restart/restart_2d.toml";
const std::string kShort = " --quiet --threads 1 --end-time 1e-3";


}  // namespace

TEST_CASE("a folder that holds a run is refused unless --resume or --overwrite", "[regression][cli]") {
  const std::string dir = fresh_dir("run_safety", "twice");
  REQUIRE(run_ibdem("run " + kScene + " --out " + dir + kShort).code == 0);
  // A stale probe file (a probe the next run does not have) and a user's own file.
  std::ofstream(fs::path(dir) / "probes" / "stale.csv") << "t,x\n0,1\n";
  std::ofstream(fs::path(dir) / "notes.txt") << "mine\n";
  const auto again = run_ibdem("run " + kScene + " --out " + dir + kShort);
  INFO(again.out);
  CHECK(again.code == 2);
  CHECK(again.out.find(dir + " holds an earlier run") != std::string::npos);
  CHECK(again.out.find("--overwrite") != std::string::npos);
  CHECK(fs::exists(fs::path(dir) / "probes" / "stale.csv"));  // nothing touched

  const auto both = run_ibdem("run " + kScene + " --out " + dir + kShort + " --resume --overwrite");
  CHECK(both.code == 2);

  const auto over = run_ibdem("run " + kScene + " --out " + dir + kShort + " --overwrite");
  INFO(over.out);
  REQUIRE(over.code == 0);
  CHECK_FALSE(fs::exists(fs::path(dir) / "probes" / "stale.csv"));
  CHECK(slurp(fs::path(dir) / "notes.txt") == "mine\n");
  CHECK(fs::exists(fs::path(dir) / "report.json"));
}

TEST_CASE("--out naming a file, or nothing, is refused", "[regression][cli]") {
  const std::string file = fresh_dir("run_safety", "a_file");
  std::ofstream(file) << "not a folder\n";
  const auto r = run_ibdem("run " + kScene + " --out " + file + kShort);
  INFO(r.out);
  CHECK(r.code == 2);
  CHECK(r.out.find("is a file, not a folder") != std::string::npos);
  const auto e = run_ibdem("run " + kScene + " --out ''" + kShort);
  CHECK(e.code == 2);
  CHECK(e.out.find("--out needs a folder name") != std::string::npos);
}

TEST_CASE("every command has its own --help, and --help-scene one table", "[regression][cli]") {
  for (const char* c : {"run", "check", "render", "plot", "geometry", "study"}) {
    const auto h = run_ibdem(std::string(c) + " --help");
    INFO(c << ": " << h.out);
    CHECK(h.code == 0);
    CHECK(h.out.find(std::string("ibdem ") + c) != std::string::npos);
  }
  const auto run = run_ibdem("run --help");
  CHECK(run.out.find("--overwrite") != std::string::npos);
  CHECK(run.out.find("--vary") == std::string::npos);  // not the study's options
  const auto gas = run_ibdem("--help-scene gas");
  CHECK(gas.code == 0);
  CHECK(gas.out.find("## [gas.boundaries]") != std::string::npos);
  CHECK(gas.out.find("## [dem]") == std::string::npos);
  const auto walls = run_ibdem("--help-scene [domain.walls]");
  CHECK(walls.out.find("## [domain.walls.*]") != std::string::npos);
  CHECK(walls.out.find("## [domain]\n") == std::string::npos);
  const auto bad = run_ibdem("--help-scene nosuch");
  CHECK(bad.code == 2);
  CHECK(bad.out.find("no such table") != std::string::npos);
}

TEST_CASE("a write that fails ends the run with exit 1 naming the file, not a crash", "[regression][run]") {
  SECTION("the file-size limit") {
    // 64 KiB: the scene's trace of 200 beads and its checkpoint need more.
    // A scene without gas: MPI's start-up (the gas's pressure solver) needs
    // some MB of shared-memory files itself and fails below ~4 MB.
    const std::string dir = fresh_dir("run_safety", "fsize");
    const auto r = run_ibdem_shell("ulimit -f 64; " + std::string(IBDEM_BINARY) + " run " + IBDEM_TEST_DATA +
                                   "/verification/walls/sheared_layer.toml --out " + dir +
                                   " --quiet --threads 1 --set output.interval=0.01 --end-time 0.05");
    INFO(r.out);
    CHECK(r.code == 1);  // not 139: HDF5's clean-up at exit crashed after a failed close
    CHECK(r.out.find(dir + "/checkpoint.h5.tmp: HDF5 could not close the checkpoint file (File too large)") !=
          std::string::npos);
    CHECK_FALSE(fs::exists(fs::path(dir) / "checkpoint.h5.tmp"));
    CHECK_FALSE(fs::exists(fs::path(dir) / "checkpoint.h5"));
  }
  SECTION("a frames folder that cannot be made") {
    // A file of that name is refused before the run as an earlier run's
    // output; a link to a place that cannot exist fails when the run makes it.
    const std::string dir = fresh_dir("run_safety", "frames_file");
    fs::create_directories(dir);
    std::ofstream(fs::path(dir) / "frames") << "in the way\n";
    CHECK(run_ibdem("run " + kScene + " --out " + dir + kShort).code == 2);
    const std::string dir2 = fresh_dir("run_safety", "frames_link");
    fs::create_directories(dir2);
    fs::create_directory_symlink("/proc/ibdem-nowhere/frames", fs::path(dir2) / "frames");
    const auto r = run_ibdem("run " + kScene + " --out " + dir2 + kShort);
    INFO(r.out);
    CHECK(r.code == 1);
    CHECK(r.out.find(dir2 + "/frames") != std::string::npos);
    CHECK_FALSE(fs::exists(fs::path(dir2) / "series.pvd"));
  }
}

TEST_CASE("run prints a start-up header with every warning; absurd output intervals are warned about",
          "[regression][cli]") {
  // check: 4 ms at 1e-7 s between frames, counted as the run counts them:
  // to its end at a whole number of gas steps, 80 x 5.01575e-5 s = 4.0126 ms.
  const auto c = run_ibdem("check " + kScene + " --set output.interval=1e-7");
  INFO(c.out);
  CHECK(c.code == 0);
  CHECK(c.out.find("warning: [output] interval = 1e-07 s writes 40126 frames") != std::string::npos);
  // run: a checkpoint every step, said before the first step, with the plan.
  const std::string dir = fresh_dir("run_safety", "header");
  const auto r = run_ibdem("run " + kScene + " --out " + dir +
                           " --quiet --threads 1 --end-time 2e-5 --set output.checkpoint_interval=1e-7");
  INFO(r.out);
  REQUIRE(r.code == 0);
  const auto header = r.out.find("ibdem run: restart_2d");
  REQUIRE(header != std::string::npos);
  CHECK(r.out.find("gas step 5.01575e-05 s") != std::string::npos);  // 108 DEM steps, as check says
  CHECK(r.out.find("frames: ") != std::string::npos);
  // The probe files' disk estimate against what a 1 ms run writes (rows
  // every 0.1 and 0.2 ms, 5 to 10 per file after the one at t = 0): within
  // 20 % (each row is taken as long as the first one written).
  const std::string dir_p = fresh_dir("run_safety", "header_probes");
  const auto rp = run_ibdem("run " + kScene + " --out " + dir_p + " --quiet --threads 1 --end-time 1e-3");
  REQUIRE(rp.code == 0);
  const auto probes = rp.out.find("; probes: ");
  REQUIRE(probes != std::string::npos);
  std::size_t files = 0;
  double written = 0;
  for (const auto& e : fs::directory_iterator(fs::path(dir_p) / "probes")) {
    ++files;
    written += static_cast<double>(fs::file_size(e.path()));
  }
  std::istringstream said(rp.out.substr(probes + 10));
  std::size_t n_said = 0;
  std::string word, unit;
  double amount = 0;
  said >> n_said >> word >> word >> amount >> unit;  // "6 files, about 1.23 kB"
  const double estimate = amount * (unit == "MB" ? 1e6 : unit == "GB" ? 1e9 : 1e3);
  INFO("estimate " << estimate << " B, written " << written << " B in " << files << " files");
  CHECK(n_said <= files);  // a histogram's file is written at the end, not estimated
  CHECK(estimate == Approx(written).epsilon(0.2));
  const auto warn = r.out.find("warning: [output] checkpoint_interval = 1e-07 s is a checkpoint every 1 steps");
  CHECK(warn != std::string::npos);
  CHECK(warn < r.out.find("ibdem: completed"));
  CHECK(slurp(fs::path(dir) / "report.json").find("checkpoint_interval = 1e-07 s") != std::string::npos);
  // The last progress line carries the health of the DEM and the gas.
  const auto last = r.out.rfind("progress: 100.0%");
  REQUIRE(last != std::string::npos);
  const std::string line = r.out.substr(last, r.out.find('\n', last) - last);
  CHECK(line.find("KE ") != std::string::npos);
  CHECK(line.find("contacts ") != std::string::npos);
  CHECK(line.find("overlap ") != std::string::npos);
  CHECK(line.find("SIMPLE ") != std::string::npos);
  CHECK(line.find("CFL ") != std::string::npos);
}
