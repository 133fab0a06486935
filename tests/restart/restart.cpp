// Checkpoints and --resume (interface.md "checkpoint.h5"; issue 5): a run
// to T and a run to T/2 resumed to T give bit-identical states, probe files
// and frames; an interrupted run (SIGTERM) writes a checkpoint, exits 130
// and continues to the same end; bad checkpoints are refused with exit 2.
//
// Tolerance: none. With the same thread count every sum runs in the same
// order, so any difference at all is a state the checkpoint did not carry.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "ibdem/io/checkpoint_file.hpp"
#include "ibdem/util/error.hpp"
#include "ibdem_command.hpp"
#include "test_files.hpp"

namespace fs = std::filesystem;
using ibdem::CheckpointReader;

namespace {

using ibdem::test::slurp;

std::string fresh_dir(const std::string& name) { return ibdem::test::fresh_dir("restart", name); }

const std::string kScene2 = std::string(IBDEM_TEST_DATA) + "/restart/restart_2d.toml";
const std::string kScene3 = std::string(IBDEM_TEST_DATA) + "/restart/restart_3d.toml";

CommandResult run(const std::string& scene, const std::string& out, const std::string& extra) {
  return run_ibdem("run " + scene + " --out " + out + " --quiet " + extra);
}

// Every entry of two checkpoints, byte for byte; returns the names that differ.
std::vector<std::string> differing_entries(const std::string& a, const std::string& b) {
  const CheckpointReader ra(a), rb(b);
  std::vector<std::string> diff;
  REQUIRE(ra.names() == rb.names());
  for (const auto& n : ra.names()) {
    if (n == "run/scene_file" || n.rfind("run/wall/", 0) == 0) continue;  // where and how long, not what
    const bool same = ra.bytes(n) == rb.bytes(n);
    if (!same) diff.push_back(n);
  }
  return diff;
}

// What a user reads: probe files, gas log, series and the last frames.
void require_same_outputs(const std::string& a, const std::string& b) {
  for (const auto& e : fs::directory_iterator(fs::path(a) / "probes")) {
    INFO(e.path().filename().string());
    CHECK(slurp(e.path()) == slurp(fs::path(b) / "probes" / e.path().filename()));
  }
  for (const char* f : {"gas_steps.csv", "series.pvd"}) {
    INFO(f);
    CHECK(slurp(fs::path(a) / f) == slurp(fs::path(b) / f));
  }
  std::size_t frames = 0;
  for (const auto& e : fs::directory_iterator(fs::path(a) / "frames")) {
    INFO(e.path().filename().string());
    CHECK(slurp(e.path()) == slurp(fs::path(b) / "frames" / e.path().filename()));
    ++frames;
  }
  CHECK(frames >= 5);
}

std::string report(const std::string& dir) { return slurp(fs::path(dir) / "report.json"); }

void require_identical_restart(const std::string& scene, const std::string& tag, const std::string& half,
                               int threads) {
  const std::string th = "--threads " + std::to_string(threads);
  const std::string full = fresh_dir(tag + "_full"), split = fresh_dir(tag + "_split");
  REQUIRE(run(scene, full, th).code == 0);
  const auto first = run(scene, split, th + " --end-time " + half);
  REQUIRE(first.code == 0);
  const auto second = run(scene, split, th + " --resume");
  INFO(second.out);
  REQUIRE(second.code == 0);
  CHECK(report(split).find("\"resumed_from\": null") == std::string::npos);
  const auto diff = differing_entries(full + "/checkpoint.h5", split + "/checkpoint.h5");
  for (const auto& d : diff) UNSCOPED_INFO("differs: " << d);
  CHECK(diff.empty());
  require_same_outputs(full, split);
}

}  // namespace

TEST_CASE("2-D: a run to T equals a run to T/2 resumed to T, bit for bit", "[restart]") {
  SECTION("one thread") { require_identical_restart(kScene2, "2d_t1", "2e-3", 1); }
  SECTION("two threads") { require_identical_restart(kScene2, "2d_t2", "2e-3", 2); }
}

TEST_CASE("3-D with free and rotating bodies and a driven gas: resumed = uninterrupted", "[restart]") {
  require_identical_restart(kScene3, "3d_t1", "1.5e-3", 1);
}

TEST_CASE("SIGTERM writes a checkpoint, exits 130, and --resume reaches the same end", "[restart]") {
  const std::string full = fresh_dir("sig_full"), cut = fresh_dir("sig_cut");
  REQUIRE(run(kScene2, full, "--threads 1").code == 0);
  // The same scene asked to run much longer, stopped once its first
  // periodic checkpoint (t = 1 ms) exists.
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    if (std::freopen("/dev/null", "w", stdout) == nullptr) _exit(99);
    execl(IBDEM_BINARY, IBDEM_BINARY, "run", kScene2.c_str(), "--out", cut.c_str(), "--quiet", "--threads", "1",
          "--end-time", "0.05", static_cast<char*>(nullptr));
    _exit(98);
  }
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(fs::path(cut) / "checkpoint.h5") && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  kill(pid, SIGTERM);
  int st = 0;
  waitpid(pid, &st, 0);
  REQUIRE(WIFEXITED(st));
  CHECK(WEXITSTATUS(st) == 130);
  const std::string rep = report(cut);
  CHECK(rep.find("\"status\": \"interrupted\"") != std::string::npos);
  CHECK(rep.find("--resume` continues") != std::string::npos);
  CHECK_FALSE(fs::exists(fs::path(cut) / "checkpoint.h5.tmp"));
  const double t_cut = CheckpointReader(cut + "/checkpoint.h5").scalar("run/time");
  INFO("interrupted at t = " << t_cut);
  REQUIRE(t_cut < 4e-3);  // the signal came before the 4 ms the comparison run ends at
  // `ibdem run --resume DIR` finds its scene in the checkpoint.
  const auto res = run_ibdem("run --resume " + cut + " --quiet --threads 1 --end-time 4e-3");
  INFO(res.out);
  REQUIRE(res.code == 0);
  CHECK(differing_entries(full + "/checkpoint.h5", cut + "/checkpoint.h5").empty());
  require_same_outputs(full, cut);
}

TEST_CASE("a format-2 checkpoint (0.5's first layout) resumes to the uninterrupted run, bit for bit", "[restart]") {
  // tests/restart/format2/run: the scene's run folder at 1 ms written by
  // commit f6a87ae (rows x width datasets, byte-array text, 17-digit floats
  // in the resolved scene). Resumed here to 2 ms, it must end as this
  // build's own run from 0 to 2 ms. Both halves run the same physics as
  // long as the DEM, gas and bodies compute as at f6a87ae; a change that
  // alters their round-off makes this comparison fail and the fixture must
  // then be written again with the build of that change's parent (the
  // scene's header says how).
  const std::string fixture = std::string(IBDEM_TEST_DATA) + "/restart/format2";
  const std::string full = fresh_dir("format2_full"), resumed = fresh_dir("format2_resumed");
  fs::remove_all(resumed);
  fs::copy(fixture + "/run", resumed, fs::copy_options::recursive);
  const CheckpointReader old(resumed + "/checkpoint.h5");
  CHECK(old.format() == "ibdem checkpoint 2");
  CHECK(old.scalar("run/time") == Approx(1e-3).margin(1e-4));
  REQUIRE(run(fixture + "/scene.toml", full, "--threads 1").code == 0);
  // The scene named as the full run names it (the checkpoint's run/scene_file
  // is where the fixture was written, not this checkout).
  const auto res = run(fixture + "/scene.toml", resumed, "--resume --threads 1");
  INFO(res.out);
  REQUIRE(res.code == 0);
  CHECK(CheckpointReader(resumed + "/checkpoint.h5").format() == "ibdem checkpoint 3");
  const auto diff = differing_entries(full + "/checkpoint.h5", resumed + "/checkpoint.h5");
  for (const auto& d : diff) UNSCOPED_INFO("differs: " << d);
  CHECK(diff.empty());
  for (const auto& e : fs::directory_iterator(fs::path(full) / "probes")) {
    INFO(e.path().filename().string());
    CHECK(slurp(e.path()) == slurp(fs::path(resumed) / "probes" / e.path().filename()));
  }
  CHECK(slurp(fs::path(full) / "gas_steps.csv") == slurp(fs::path(resumed) / "gas_steps.csv"));
}

TEST_CASE("bad checkpoints are refused with exit 2 and a message naming the file", "[restart]") {
  const std::string good = fresh_dir("good");
  REQUIRE(run(kScene2, good, "--threads 1 --end-time 1e-3").code == 0);
  const fs::path ck = fs::path(good) / "checkpoint.h5";
  const std::string bytes = slurp(ck);
  REQUIRE(bytes.size() > 10000);
  auto resume_with = [&](const std::string& name, const std::string& content) {
    const std::string d = fresh_dir(name);
    fs::copy(good, d, fs::copy_options::recursive);
    std::ofstream(fs::path(d) / "checkpoint.h5", std::ios::binary | std::ios::trunc) << content;
    return run(kScene2, d, "--threads 1 --resume");
  };
  SECTION("truncated") {
    const auto r = resume_with("truncated", bytes.substr(0, bytes.size() / 2));
    INFO(r.out);
    CHECK(r.code == 2);
    CHECK(r.out.find("checkpoint.h5") != std::string::npos);
    CHECK(r.out.find("no state can be resumed") != std::string::npos);
  }
  SECTION("one byte altered in the data") {
    std::string bad = bytes;
    // The middle of the file lies in the particle arrays' data.
    for (std::size_t k = bad.size() / 2; k < bad.size() / 2 + 8; ++k) bad[k] = static_cast<char>(bad[k] ^ 0x5a);
    const auto r = resume_with("altered", bad);
    INFO(r.out);
    CHECK(r.code == 2);
    CHECK(r.out.find("checkpoint.h5") != std::string::npos);
  }
  SECTION("not HDF5") {
    const auto r = resume_with("text", "not a checkpoint\n");
    CHECK(r.code == 2);
    CHECK(r.out.find("not a readable HDF5 file") != std::string::npos);
  }
  SECTION("missing") {
    const std::string d = fresh_dir("missing");
    const auto r = run(kScene2, d, "--resume");
    CHECK(r.code == 2);
    CHECK(r.out.find("no checkpoint here") != std::string::npos);
  }
  SECTION("written by another scene") {
    const std::string other = fresh_dir("other");
    REQUIRE(run(kScene3, other, "--threads 1 --end-time 2e-4").code == 0);
    const auto r = run(kScene2, other, "--threads 1 --resume");
    INFO(r.out);
    CHECK(r.code == 2);
    CHECK(r.out.find("written by another scene") != std::string::npos);
  }
  SECTION("a folder without --resume") {
    const auto r = run_ibdem("run " + good);
    CHECK(r.code == 2);
    CHECK(r.out.find("--resume") != std::string::npos);
  }
}

TEST_CASE("a checkpoint write that does not finish leaves the last good one", "[restart]") {
  const std::string d = fresh_dir("writer");
  fs::create_directories(d);
  const std::string path = d + "/checkpoint.h5";
  {
    ibdem::CheckpointWriter w(path);
    w.array("a", std::vector<double>{1.0, 2.0, 3.0});
    w.write_text("t", "first");
    w.commit();
  }
  {
    ibdem::CheckpointWriter w(path);  // e.g. a failure while writing: destroyed without commit()
    w.array("a", std::vector<double>{9.0});
  }
  CHECK_FALSE(fs::exists(path + ".tmp"));
  const CheckpointReader r(path);
  CHECK(r.read_doubles("a", 1) == std::vector<double>{1.0, 2.0, 3.0});
  CHECK(r.read_text("t") == "first");
  std::vector<std::int64_t> ints;
  CHECK_THROWS_AS(r.array("missing", ints), ibdem::InputError);
}

// A multi-rank checkpoint's rows and pair springs arrive in pieces
// (dem/checkpoint_pieces.hpp): each entry written so must read back as the
// same entry written whole, byte for byte (CheckpointReader::bytes), and
// its checksum must verify. The sizes straddle the writer's chunks (65,536
// values, deflated) with pieces that end inside them, and include an empty
// entry; misuse is refused rather than written.
TEST_CASE("an entry written in pieces reads as the same entry written whole", "[restart]") {
  const std::string d = fresh_dir("pieces");
  fs::create_directories(d);
  const std::size_t rows = 50'001, width = 4;
  std::vector<double> v(rows * width);
  std::vector<std::int64_t> ids(rows * 2);
  for (std::size_t k = 0; k < v.size(); ++k) v[k] = std::sin(0.001 * k) * 1e-3 + k;
  for (std::size_t k = 0; k < ids.size(); ++k) ids[k] = static_cast<std::int64_t>(k * 7919 % 100'003);
  {
    ibdem::CheckpointWriter w(d + "/whole.h5");
    w.write("rows", v, width);
    w.write("ids", ids, 2);
    w.write("empty", std::vector<double>{}, 3);
    w.commit();
  }
  {
    ibdem::CheckpointWriter w(d + "/pieces.h5");
    w.begin_rows("rows", 'd', rows, width);
    w.begin_rows("ids", 'i', rows, 2);
    w.begin_rows("empty", 'd', 0, 3);
    std::size_t at = 0, piece = 1;
    while (at < rows) {  // pieces of 1, 2, 4, ... 8192 rows, then 8192 each: none on a chunk's edge
      const std::size_t n = std::min(rows - at, piece);
      w.put_rows("rows", v.data() + at * width, n);
      w.put_rows("ids", ids.data() + at * 2, n);
      at += n;
      piece = std::min<std::size_t>(2 * piece, 8192);
    }
    w.end_rows("empty");
    w.end_rows("ids");
    w.end_rows("rows");
    w.commit();
  }
  const CheckpointReader whole(d + "/whole.h5"), pieces(d + "/pieces.h5");  // both verify their checksums
  REQUIRE(pieces.names() == whole.names());
  for (const auto& name : whole.names()) {
    INFO(name);
    CHECK(pieces.bytes(name) == whole.bytes(name));
  }
  CHECK(pieces.read_doubles("rows", width) == v);
  // Read back in pieces (a resumed run of many ranks): rows of the large
  // entries (left in the file, read on demand) and of a small one (held).
  CHECK(pieces.rows("rows") == rows);
  CHECK(pieces.rows("ids") == rows);
  CHECK(pieces.rows("empty") == 0);
  CHECK(pieces.read_double_rows("rows", width, 49'990, 11) ==
        std::vector<double>(v.begin() + 49'990 * width, v.begin() + 50'001 * width));
  CHECK(pieces.read_integer_rows("ids", 2, 7, 3) == std::vector<std::int64_t>(ids.begin() + 14, ids.begin() + 20));
  CHECK(whole.read_double_rows("rows", width, 0, 2) == std::vector<double>(v.begin(), v.begin() + 2 * width));
  CHECK_THROWS_AS(pieces.read_double_rows("rows", width, 49'995, 7), ibdem::InputError);  // past the end
  CHECK_THROWS_AS(pieces.read_double_rows("rows", 3, 0, 1), ibdem::InputError);           // another width

  ibdem::CheckpointWriter w(d + "/bad.h5");
  w.begin_rows("a", 'd', 3, 1);
  const double x[4] = {1, 2, 3, 4};
  CHECK_THROWS_AS(w.put_rows("a", x, 4), ibdem::RunError);  // more rows than begun
  CHECK_THROWS_AS(w.put_rows("a", ids.data(), 1), ibdem::RunError);  // integers into doubles
  w.put_rows("a", x, 2);
  CHECK_THROWS_AS(w.end_rows("a"), ibdem::RunError);  // 2 of 3 rows
  CHECK_THROWS_AS(w.put_rows("never begun", x, 1), ibdem::RunError);
  w.begin_rows("b", 'd', 1, 1);
  CHECK_THROWS_AS(w.commit(), ibdem::RunError);  // an entry not ended
}

TEST_CASE("settling is kept at once: killed after it, --resume ends as the uninterrupted run", "[restart]") {
  // With checkpoints 1 s apart the only one before the kill is the t = 0
  // checkpoint written after settling; SIGKILL gives the run no chance to
  // write another.
  const std::string every = " --set output.checkpoint_interval=1";
  const std::string full = fresh_dir("settle_full"), cut = fresh_dir("settle_cut");
  REQUIRE(run(kScene2, full, "--threads 1" + every).code == 0);
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    if (std::freopen("/dev/null", "w", stdout) == nullptr) _exit(99);
    execl(IBDEM_BINARY, IBDEM_BINARY, "run", kScene2.c_str(), "--out", cut.c_str(), "--quiet", "--threads", "1",
          "--set", "output.checkpoint_interval=1", "--end-time", "0.05", static_cast<char*>(nullptr));
    _exit(98);
  }
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(fs::path(cut) / "checkpoint.h5") && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  kill(pid, SIGKILL);
  int st = 0;
  waitpid(pid, &st, 0);
  REQUIRE(WIFSIGNALED(st));
  const CheckpointReader at_kill(cut + "/checkpoint.h5");
  CHECK(at_kill.scalar("run/time") == 0.0);
  std::vector<double> setup;
  at_kill.array("run/setup", setup, 3);
  CHECK(setup[0] > 0);  // settle steps: the checkpoint holds the settled bed
  const auto res = run_ibdem("run --resume " + cut + " --quiet --threads 1 --end-time 4e-3" + every);
  INFO(res.out);
  REQUIRE(res.code == 0);
  CHECK(report(cut).find("\"resumed_from\": 0") != std::string::npos);
  CHECK(differing_entries(full + "/checkpoint.h5", cut + "/checkpoint.h5").empty());
  require_same_outputs(full, cut);
}

TEST_CASE("settling answers SIGINT within 2 s with exit 130", "[restart]") {
  // A settling that would not end by itself (settle_speed far below reach,
  // settle_max_time 100 s): before t = 0 nothing can be kept, but the stop
  // must come at once, with the reason.
  const std::string cut = fresh_dir("settle_sigint");
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    if (std::freopen((cut + ".log").c_str(), "w", stderr) == nullptr) _exit(99);
    if (std::freopen("/dev/null", "w", stdout) == nullptr) _exit(99);
    execl(IBDEM_BINARY, IBDEM_BINARY, "run", kScene2.c_str(), "--out", cut.c_str(), "--quiet", "--threads", "1",
          "--set", "dem.settle_speed=1e-12", "--set", "dem.settle_max_time=100", static_cast<char*>(nullptr));
    _exit(98);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // well into settling (it takes > 100 s)
  const auto t0 = std::chrono::steady_clock::now();
  kill(pid, SIGINT);
  int st = 0;
  waitpid(pid, &st, 0);
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  REQUIRE(WIFEXITED(st));
  CHECK(WEXITSTATUS(st) == 130);
  CHECK(waited < 2.0);
  const std::string err = slurp(cut + ".log");
  INFO(err);
  CHECK(err.find("interrupted while settling") != std::string::npos);
  CHECK_FALSE(fs::exists(fs::path(cut) / "checkpoint.h5"));
}
