// `mpirun -np N ibdem run` (issue 19): the outputs of 2 and 4 ranks against
// one rank's, and what is refused on more than one rank.
//
// tests/mpi/bed_3d.toml: 3,000 spheres of two materials thrown across a box
// periodic along x onto a sliding floor, 1,500 DEM steps, 108 neighbor-list
// rebuilds. Tolerances: 1e-9 m on every traced position and the height
// difference, 1e-9 of the largest floor force on each force row (the
// issue's 1e-9 m; the ranks sum each particle's forces in another order,
// a round-off difference; measured: positions equal in the 12 digits the
// probes print, the floor's instantaneous force, the most sensitive
// number, 2.0e-10 of its largest on 2 and 4 ranks); the
// velocity histogram at most one particle in another bin; series.pvd, the
// frame count, the particle count, the rebuilds and the contacts exactly.
// Beyond 1,500 steps these grow about 100-fold per 250 steps once the
// particles land (chaos: docs/scaling.md), which is why the run ends there.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "csv_data.hpp"
#include "ibdem_command.hpp"
#include "test_files.hpp"

namespace fs = std::filesystem;
using ibdem::test::num;
using ibdem::test::read_csv;
using ibdem::test::slurp;

namespace {

const std::string kBed = std::string(IBDEM_TEST_DATA) + "/mpi/bed_3d.toml";

CommandResult mpirun(int np, const std::string& args) {
  return run_ibdem_shell("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " + std::string(IBDEM_MPIEXEC) +
                         " --oversubscribe -np " + std::to_string(np) + " " + IBDEM_BINARY + " " + args);
}

std::string report_value(const std::string& dir, const std::string& key) {
  const std::string r = slurp(fs::path(dir) / "report.json");
  const auto at = r.find("\"" + key + "\": ");
  REQUIRE(at != std::string::npos);
  return r.substr(at + key.size() + 4, r.find_first_of(",\n", at) - at - key.size() - 4);
}

}  // namespace

TEST_CASE("2 and 4 ranks write the probes, frames and report of one rank", "[mpi][run]") {
  const std::string one = ibdem::test::fresh_dir("mpi_run", "one");
  const auto r1 = run_ibdem("run " + kBed + " --out " + one + " --quiet --threads 1");
  INFO(r1.out);
  REQUIRE(r1.code == 0);
  for (int np : {2, 4}) {
    const std::string dir = ibdem::test::fresh_dir("mpi_run", "ranks" + std::to_string(np));
    const auto r = mpirun(np, "run " + kBed + " --out " + dir + " --quiet --threads 1");
    INFO(np << " ranks: " << r.out);
    REQUIRE(r.code == 0);
    CHECK(r.out.find(std::to_string(np) + " MPI ranks, slabs along x") != std::string::npos);
    CHECK(report_value(dir, "ranks") == std::to_string(np));
    for (const char* key : {"particles", "neighbor_builds", "active_contacts", "listed_pairs", "frames"})
      CHECK(report_value(dir, key) == report_value(one, key));
    CHECK(slurp(fs::path(dir) / "series.pvd") == slurp(fs::path(one) / "series.pvd"));

    const auto ta = read_csv(one + "/probes/tracer.csv"), tb = read_csv(dir + "/probes/tracer.csv");
    REQUIRE(ta.size() == tb.size());
    REQUIRE(ta.size() == 13 * 5);
    double dx = 0;
    for (std::size_t k = 0; k < ta.size(); ++k) {
      REQUIRE(ta[k].at("id") == tb[k].at("id"));
      for (const char* c : {"x", "y", "z"}) dx = std::max(dx, std::abs(num(ta[k], c) - num(tb[k], c)));
    }
    const auto la = read_csv(one + "/probes/layers.csv"), lb = read_csv(dir + "/probes/layers.csv");
    REQUIRE(la.size() == lb.size());
    for (std::size_t k = 0; k < la.size(); ++k) dx = std::max(dx, std::abs(num(la[k], "dh") - num(lb[k], "dh")));
    UNSCOPED_INFO(np << " ranks: largest position difference " << dx << " m");
    CHECK(dx < 1e-9);

    const auto fa = read_csv(one + "/probes/floor.csv"), fb = read_csv(dir + "/probes/floor.csv");
    REQUIRE(fa.size() == fb.size());
    double scale = 0, df = 0;
    for (std::size_t k = 0; k < fa.size(); ++k)
      for (const char* c : {"force_x", "force_y", "force_z"}) {
        scale = std::max(scale, std::abs(num(fa[k], c)));
        df = std::max(df, std::abs(num(fa[k], c) - num(fb[k], c)));
      }
    UNSCOPED_INFO(np << " ranks: floor force " << df / scale << " of its largest");
    CHECK(scale > 0);
    CHECK(df <= 1e-9 * scale);

    const auto ha = read_csv(one + "/probes/speeds.csv"), hb = read_csv(dir + "/probes/speeds.csv");
    REQUIRE(ha.size() == hb.size());
    double moved = 0;
    for (std::size_t k = 0; k < ha.size(); ++k) moved += std::abs(num(ha[k], "fraction") - num(hb[k], "fraction"));
    CHECK(moved <= 2.0 / 3000 + 1e-12);  // at most one particle in another bin
  }
}

TEST_CASE("the gas alone on 2 and 4 ranks follows one rank to round-off", "[mpi][run][gas]") {
  // scenes/cylinder_crossflow_2d.toml (240 x 160 cells, the cylinder, Re
  // 100) for 80 gas steps: the grid divided into slabs, each rank stepping
  // its own (docs/parallel.md). Each quantity within 1e-9
  // of its vector's largest magnitude over the run: the cylinder's gas
  // force, its torque (against the largest force x the radius, 1 mm), the
  // wake's velocity, pressure and density (hypre's sums in another order:
  // round-off; measured: printed). The flow is symmetric: the lift, the
  // torque and the wake's cross velocity are round-off themselves (1e-9 N
  // against 2.6e-7 N of drag), so they are measured against the vector,
  // not their own size.
  const std::string scene = std::string(IBDEM_SOURCE_DIR) + "/scenes/cylinder_crossflow_2d.toml";
  const std::string args = " --end-time 0.01 --quiet --threads 1";
  const std::string one = ibdem::test::fresh_dir("mpi_run", "gas_one");
  const auto r1 = run_ibdem("run " + scene + " --out " + one + args);
  INFO(r1.out);
  REQUIRE(r1.code == 0);
  using Cols = std::vector<std::string>;
  struct Group {
    const char* probe;
    Cols cols;    // the compared columns
    Cols scale;   // the vector whose largest magnitude over the run is the scale
    double arm;   // scale x arm (the torque: the radius)
  };
  const std::vector<Group> groups = {
      {"cylinder", {"force_gas_x", "force_gas_y"}, {"force_gas_x", "force_gas_y"}, 1.0},
      {"cylinder", {"torque_gas_z"}, {"force_gas_x", "force_gas_y"}, 1e-3},
      {"wake", {"ux", "uy"}, {"ux", "uy"}, 1.0},
      {"wake", {"p"}, {"p"}, 1.0},
      {"wake", {"rho"}, {"rho"}, 1.0}};
  // Every group of `dir`'s probes against one rank's.
  auto compare = [&](const std::string& dir, const std::string& label) {
    for (const Group& g : groups) {
      const auto a = read_csv(one + "/probes/" + g.probe + ".csv"), b = read_csv(dir + "/probes/" + g.probe + ".csv");
      REQUIRE(a.size() == b.size());
      REQUIRE(a.size() > 10);
      double scale = 0, d = 0;
      for (std::size_t k = 0; k < a.size(); ++k) {
        double m = 0;
        for (const auto& c : g.scale) m += num(a[k], c) * num(a[k], c);
        scale = std::max(scale, std::sqrt(m) * g.arm);
        for (const auto& c : g.cols) d = std::max(d, std::abs(num(a[k], c) - num(b[k], c)));
      }
      std::printf("gas alone, %s, %s %s: largest difference %.2g of the scale\n", label.c_str(), g.probe,
                  g.cols.front().c_str(), d / scale);
      INFO(label << ", " << g.probe << " " << g.cols.front());
      CHECK(scale > 0);
      CHECK(d <= 1e-9 * scale);
    }
    CHECK(slurp(fs::path(dir) / "series.pvd") == slurp(fs::path(one) / "series.pvd"));
  };
  for (int np : {2, 4}) {
    const std::string dir = ibdem::test::fresh_dir("mpi_run", "gas_ranks" + std::to_string(np));
    const auto r = mpirun(np, "run " + scene + " --out " + dir + args);
    INFO(np << " ranks: " << r.out);
    REQUIRE(r.code == 0);
    CHECK(r.out.find(std::to_string(np) + " MPI ranks, the gas alone: the grid divided into slabs") !=
          std::string::npos);
    CHECK(report_value(dir, "gas_steps") == report_value(one, "gas_steps"));
    const double m1 = std::stod(report_value(one, "mass_final")), mn = std::stod(report_value(dir, "mass_final"));
    CHECK(std::abs(mn - m1) <= 1e-14 * m1);  // the slabs' masses gathered: round-off of the solves
    compare(dir, std::to_string(np) + " ranks");
  }
  // Checkpointed half-way on 2 ranks (the slabs gathered into one file),
  // continued on 1 and on 4; checkpointed on 1, continued on 2.
  const std::string half = " --end-time 0.005 --quiet --threads 1 --set output.checkpoint_interval=0.005";
  for (const auto& [first, then] : std::vector<std::pair<int, int>>{{2, 1}, {2, 4}, {1, 2}}) {
    const std::string label = std::to_string(first) + " -> " + std::to_string(then) + " ranks";
    const std::string dir = ibdem::test::fresh_dir("mpi_run", "gas_resume" + std::to_string(first) + std::to_string(then));
    const auto a = first == 1 ? run_ibdem("run " + scene + " --out " + dir + half)
                              : mpirun(first, "run " + scene + " --out " + dir + half);
    INFO(label << ": " << a.out);
    REQUIRE(a.code == 0);
    const std::string rest =
        "run " + scene + " --out " + dir + " --resume" + args + " --set output.checkpoint_interval=0.005";
    const auto b = then == 1 ? run_ibdem(rest) : mpirun(then, rest);
    INFO(b.out);
    REQUIRE(b.code == 0);
    compare(dir, label);
  }
}

TEST_CASE("on more than one rank, what is not divided yet is refused once, with exit 2", "[mpi][run]") {
  const std::string gas_alone = std::string(IBDEM_SOURCE_DIR) + "/scenes/cylinder_crossflow_2d.toml";
  const auto g = mpirun(4, "run " + gas_alone + " --out " + ibdem::test::fresh_dir("mpi_run", "gas_alone") +
                               " --quiet --set gas.cells=[3,160]");
  INFO(g.out);
  CHECK(g.code == 2);
  CHECK(g.out.find("[gas] cells has 3 along x, too few for 4 MPI ranks") != std::string::npos);
  const std::string dir = ibdem::test::fresh_dir("mpi_run", "resume");
  const auto r = mpirun(2, "run " + kBed + " --out " + dir + " --resume");  // nothing to resume
  INFO(r.out);
  CHECK(r.code == 2);
  CHECK(r.out.find("no checkpoint here") != std::string::npos);
  const auto bad = mpirun(2, "run " + kBed + " --out " + dir + " --set dem.time_step=-1");
  INFO(bad.out);
  CHECK(bad.code == 2);
  const std::string msg = "[dem] time_step = -1";
  const auto first = bad.out.find(msg);
  CHECK(first != std::string::npos);
  CHECK(bad.out.find(msg, first + 1) == std::string::npos);  // said by rank 0 only
  // A domain too short for the slabs: 4 ranks on a box 0.45 x 0.45 mm across gravity.
  const auto thin = mpirun(4, "run " + kBed + " --out " + ibdem::test::fresh_dir("mpi_run", "thin") +
                                  " --set domain.upper=[0.00045,0.00045,0.0024] --set particles.0.count=20"
                                  " --set particles.1.count=10 --set particles.0.insert.upper=[0.00045,0.00045,0.0012]"
                                  " --set particles.1.insert.upper=[0.00045,0.00045,0.0024] --set probes.0.ids=[0,1]");
  INFO(thin.out);
  CHECK(thin.code == 2);
  CHECK(thin.out.find("too short for 4 slabs") != std::string::npos);
  // check refuses it too, given the rank count (--ranks, or under mpirun), said once.
  const std::string thin_keys = " --set domain.upper=[0.00045,0.00045,0.0024] --set particles.0.count=20"
                                " --set particles.1.count=10 --set particles.0.insert.upper=[0.00045,0.00045,0.0012]"
                                " --set particles.1.insert.upper=[0.00045,0.00045,0.0024] --set probes.0.ids=[0,1]";
  const auto checked = run_ibdem("check " + kBed + thin_keys + " --ranks 4");
  INFO(checked.out);
  CHECK(checked.code == 2);
  CHECK(checked.out.find("too short for 4 slabs") != std::string::npos);
  CHECK(run_ibdem("check " + kBed + thin_keys).code == 0);  // one rank takes it
  const auto under = mpirun(4, "check " + kBed + thin_keys);
  INFO(under.out);
  CHECK(under.code == 2);
  const auto said = under.out.find("too short for 4 slabs");
  CHECK(said != std::string::npos);
  CHECK(under.out.find("too short for 4 slabs", said + 1) == std::string::npos);
  const auto plan = run_ibdem("check " + kBed + " --ranks 2");
  INFO(plan.out);
  CHECK(plan.code == 0);
  CHECK(plan.out.find("ranks      2 MPI ranks, slabs along x cut at equal particle counts") != std::string::npos);
  // Rank 0 alone makes the particles (parallel/particle_scatter.hpp): an
  // insertion it refuses ends the others too, said once, exit 2, no hang.
  const auto ins = mpirun(4, "run " + kBed + " --out " + ibdem::test::fresh_dir("mpi_run", "insert") +
                                 " --set particles.1.insert.upper=[0.0036,0.0012,0.00125]");
  INFO(ins.out);
  CHECK(ins.code == 2);
  const std::string thinner = "the insertion region is thinner along z";
  const auto at = ins.out.find(thinner);
  CHECK(at != std::string::npos);
  CHECK(ins.out.find(thinner, at + 1) == std::string::npos);
}

// On several ranks rank 0 writes the checkpoint while the others serve its
// pieces (dem/checkpoint_pieces.hpp). A write that fails part-way (here the
// file-size limit of every rank, 400 kB: the frames fit, the checkpoint of
// ~560 kB does not) must end the session and the run, exit 1 naming the
// file, on every rank, without a hang (`timeout` turns one into exit 124)
// and without a partial file. TCP between the ranks: the shared-memory
// transport's own files exceed the limit.
TEST_CASE("a checkpoint that fails part-way on 2 and 4 ranks fails the run with exit 1, not a hang",
          "[mpi][run][restart]") {
  for (const int np : {2, 4}) {
    const std::string dir = ibdem::test::fresh_dir("mpi_run", "ckpt_fail_" + std::to_string(np));
    const auto r = run_ibdem_shell("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 timeout 300 " +
                                   std::string(IBDEM_MPIEXEC) + " --oversubscribe --mca btl self,tcp -np " +
                                   std::to_string(np) + " sh -c 'ulimit -f 400; exec " + IBDEM_BINARY + " run " + kBed +
                                   " --out " + dir + " --quiet --threads 1 --set output.checkpoint_interval=2e-4'");
    INFO(np << " ranks: " << r.out);
    CHECK(r.code == 1);
    CHECK(r.out.find(dir + "/checkpoint.h5.tmp: HDF5 could not") != std::string::npos);
    CHECK(report_value(dir, "status") == "\"failed\"");
    CHECK_FALSE(fs::exists(fs::path(dir) / "checkpoint.h5.tmp"));
    CHECK_FALSE(fs::exists(fs::path(dir) / "checkpoint.h5"));
  }
}

// A run checkpointed on one rank continues on 2 and 4; one checkpointed on
// 2 continues on 1 and 4: each ends within round-off of the uninterrupted
// one-rank run, with the tolerances above. The resumed run builds its
// neighbor list afresh from the positions at the last build (so rebuilds
// and the wrapping of periodic positions fall at the same steps); only its
// force sums run in another order. Measured: positions equal in all 12
// printed digits, floor force 4e-12 (1 -> N) and 2e-10 (2 -> N, the first
// half's own) of its largest. Built from the current positions instead, the
// rebuild schedule moved and the floor force drifted to 4e-3 by the end.
TEST_CASE("a checkpoint of one rank count resumes on another, to round-off", "[mpi][run][restart]") {
  const std::string ck = " --set output.checkpoint_interval=2e-4 --quiet --threads 1";
  const std::string full = ibdem::test::fresh_dir("mpi_run", "resume_full");
  REQUIRE(run_ibdem("run " + kBed + " --out " + full + ck).code == 0);
  struct Case {
    int first, then;
  };
  for (const Case c : {Case{1, 2}, Case{1, 4}, Case{2, 1}, Case{2, 4}}) {
    const std::string dir =
        ibdem::test::fresh_dir("mpi_run", "resume_" + std::to_string(c.first) + "_" + std::to_string(c.then));
    auto launch = [&](int np, const std::string& args) {
      return np == 1 ? run_ibdem(args) : mpirun(np, args);
    };
    const auto a = launch(c.first, "run " + kBed + " --out " + dir + ck + " --end-time 3e-4");
    INFO(c.first << " then " << c.then << " ranks: " << a.out);
    REQUIRE(a.code == 0);
    const auto b = launch(c.then, "run " + kBed + " --out " + dir + ck + " --resume");
    INFO(b.out);
    REQUIRE(b.code == 0);
    CHECK(report_value(dir, "ranks") == std::to_string(c.then));
    const auto ta = read_csv(full + "/probes/tracer.csv"), tb = read_csv(dir + "/probes/tracer.csv");
    REQUIRE(ta.size() == tb.size());
    double dx = 0;
    for (std::size_t k = 0; k < ta.size(); ++k)
      for (const char* col : {"x", "y", "z"}) dx = std::max(dx, std::abs(num(ta[k], col) - num(tb[k], col)));
    const auto fa = read_csv(full + "/probes/floor.csv"), fb = read_csv(dir + "/probes/floor.csv");
    REQUIRE(fa.size() == fb.size());
    double scale = 0, df = 0;
    for (std::size_t k = 0; k < fa.size(); ++k)
      for (const char* col : {"force_z", "impulse_z"}) {
        scale = std::max(scale, std::abs(num(fa[k], col)));
        df = std::max(df, std::abs(num(fa[k], col) - num(fb[k], col)));
      }
    UNSCOPED_INFO(c.first << " -> " << c.then << " ranks: positions " << dx << " m, floor " << df / scale);
    CHECK(dx < 1e-9);
    CHECK(df <= 1e-9 * scale);
    CHECK(slurp(fs::path(dir) / "series.pvd") == slurp(fs::path(full) / "series.pvd"));
  }
}

// A scene settled on one rank and checkpointed at 0.2 ms, continued on 1,
// 2 and 4 ranks, and on 2 ranks to 1 ms then on 1 rank to the end: each
// against the one-rank continuation. Traced positions within 1e-9 m (the
// issue's figure) up to `moved_until`; the gas and body columns of `probes`
// within 1e-9 of each column's largest value up to `until`; the probes of
// `exact` equal in every printed digit over the whole run; series.pvd and
// the frame count exactly. Prints what it measured after `until` too.
struct ProbeColumns {
  const char* file;
  std::vector<const char*> cols;
};

void continued_on_ranks(const std::string& scene, const std::string& tag, double moved_until, double until,
                        std::size_t samples,
                        std::size_t traced, const std::vector<ProbeColumns>& probes,
                        const std::vector<const char*>& exact) {
  const std::string opts = " --quiet --threads 1";
  const std::string start = ibdem::test::fresh_dir("mpi_run", tag + "_start");
  const auto s0 = run_ibdem("run " + scene + " --out " + start + opts + " --end-time 2e-4");
  INFO(s0.out);
  REQUIRE(s0.code == 0);
  auto copy_of_start = [&](const std::string& name) {
    const std::string dir = ibdem::test::fresh_dir("mpi_run", tag + "_" + name);
    fs::copy(start, dir, fs::copy_options::recursive);
    return dir;
  };
  const std::string one = copy_of_start("1");
  const auto r1 = run_ibdem("run " + scene + " --out " + one + opts + " --resume");
  INFO(r1.out);
  REQUIRE(r1.code == 0);
  struct Case {
    std::string name;
    std::vector<int> ranks;  // the rank count of each leg; a leg but the last ends at 1 ms
  };
  for (const Case& c : {Case{"2", {2}}, Case{"4", {4}}, Case{"2_1", {2, 1}}}) {
    const std::string dir = copy_of_start(c.name);
    for (std::size_t leg = 0; leg < c.ranks.size(); ++leg) {
      const int np = c.ranks[leg];
      const std::string args = "run " + scene + " --out " + dir + opts + " --resume" +
                               (leg + 1 < c.ranks.size() ? " --end-time 1e-3" : "");
      const auto r = np == 1 ? run_ibdem(args) : mpirun(np, args);
      INFO(tag << " " << c.name << " leg " << leg << ": " << r.out);
      REQUIRE(r.code == 0);
    }
    const std::string name = tag + " " + c.name;
    CHECK(report_value(dir, "ranks") == std::to_string(c.ranks.back()));
    CHECK(report_value(dir, "frames") == report_value(one, "frames"));
    CHECK(slurp(fs::path(dir) / "series.pvd") == slurp(fs::path(one) / "series.pvd"));
    const auto ta = read_csv(one + "/probes/tracer.csv"), tb = read_csv(dir + "/probes/tracer.csv");
    REQUIRE(ta.size() == tb.size());
    REQUIRE(ta.size() == samples * traced);
    double dx = 0, dx_late = 0;
    for (std::size_t k = 0; k < ta.size(); ++k) {
      REQUIRE(ta[k].at("id") == tb[k].at("id"));
      double& worst = num(ta[k], "t") <= moved_until ? dx : dx_late;
      for (const char* col : {"x", "y"}) worst = std::max(worst, std::abs(num(ta[k], col) - num(tb[k], col)));
    }
    UNSCOPED_INFO(name << " ranks: largest position difference " << dx << " m to " << moved_until << " s, " << dx_late
                       << " m after");
    std::printf("%s ranks: largest position difference %.2g m to %g s, %.2g m after\n", name.c_str(), dx, moved_until,
                dx_late);
    CHECK(dx < 1e-9);
    for (const ProbeColumns& pr : probes) {
      const auto a = read_csv(one + "/probes/" + pr.file + ".csv"), b = read_csv(dir + "/probes/" + pr.file + ".csv");
      REQUIRE(a.size() == b.size());
      REQUIRE(a.size() >= samples);
      for (const char* col : pr.cols) {
        double scale = 0, early = 0, late = 0;
        for (std::size_t k = 0; k < a.size(); ++k) scale = std::max(scale, std::abs(num(a[k], col)));
        for (std::size_t k = 0; k < a.size(); ++k) {
          REQUIRE(num(a[k], "t") == num(b[k], "t"));
          double& worst = num(a[k], "t") <= until ? early : late;
          worst = std::max(worst, std::abs(num(a[k], col) - num(b[k], col)) / scale);
        }
        UNSCOPED_INFO(name << " ranks: " << pr.file << " " << col << " " << early << " of its largest to " << until
                           << " s, " << late << " after");
        std::printf("%s ranks: %s %s %.2g of its largest to %g s, %.2g after\n", name.c_str(), pr.file, col, early,
                    until, late);
        CHECK(scale > 0);
        CHECK(early <= 1e-9);
      }
    }
    for (const char* file : exact)
      CHECK(slurp(fs::path(dir) / "probes" / (std::string(file) + ".csv")) ==
            slurp(fs::path(one) / "probes" / (std::string(file) + ".csv")));
  }
}

// With gas (tests/mpi/bed_2d_gas.toml: 600 spheres in a 2-D bed periodic
// along x, a 24 x 30 grid, inflow ramping to 0.2 m/s over 2 ms, the bed
// bubbling after): the particles divided, the gas whole on every rank with
// the void fraction and drag sums of all ranks (gas_particle_coupling.hpp);
// the held drag travels with its particle and in the gathered checkpoint
// (2 -> 1). Settling itself on several ranks is not compared here: 53,000
// steps of pluviation amplify the round-off of the force sums to a third
// of a diameter (chaos). Measured: positions within 3.2e-10 m (2 ranks) and
// 4.7e-10 m (4) over all 8,200 steps; the gas probes within 2.6e-10 of
// their largest to 2 ms (the small sideways velocity on 4 ranks; the
// pressure drop 2.4e-12), where the bed starts to bubble and differences
// grow chaotically (at 4 ms: pressure drop 5e-7, sideways velocity 1e-4).
TEST_CASE("with gas, a settled bed continued on 2 and 4 ranks follows one rank to round-off", "[mpi][run][gas]") {
  const std::vector<const char*> gas = {"p", "rho", "ux", "uy", "void_fraction"};
  continued_on_ranks(std::string(IBDEM_TEST_DATA) + "/mpi/bed_2d_gas.toml", "gas", 4.1e-3, 2.01e-3, 21, 5,
                     {{"dp", {"dp"}}, {"gas_low", gas}, {"gas_high", gas}}, {});
}

// With bodies and gas (tests/restart/restart_2d.toml: 400 spheres, a tube
// oscillating sideways through the bed at 100 Hz, a free disc falling onto
// it, inflow ramping to 0.2 m/s): the bodies whole on every rank, the
// particles' contact forces on them summed over the ranks each step (so the
// free disc moves alike everywhere), the body springs travelling with their
// particle and in the gathered checkpoint. Measured to 2 ms (4,100 DEM
// steps after the resume): traced positions within 1e-14 m, the pressure drop within 2e-11 of its largest on 4 ranks, the
// disc's pose, speed and gas force within 1e-10; the annulus void fraction
// and residence index probes identical over the whole run. After 2 ms the
// stirred bed amplifies the round-off (at 4 ms: positions 2.6e-9 m,
// pressure drop 9e-4 of its largest): chaos, as in docs/parallel.md.
TEST_CASE("with bodies, a bed stirred by a tube continued on 2 and 4 ranks follows one rank to round-off",
          "[mpi][run][bodies]") {
  continued_on_ranks(std::string(IBDEM_TEST_DATA) + "/restart/restart_2d.toml", "bodies", 2.01e-3, 2.01e-3, 21, 2,
                     {{"dp", {"dp"}},
                      {"disc", {"x", "y", "vx", "vy", "omega_z", "force_gas_x", "force_gas_y", "torque_gas_z"}}},
                     {"annulus", "residence"});
}
