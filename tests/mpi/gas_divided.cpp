// The gas solver stepping its slab of a grid divided between MPI ranks
// (GasSolver on gas/ghost_exchange.hpp, parallel/gas_halo.hpp) against the
// same solver on the whole grid on one process. Run under mpirun with 1, 2
// and 4 ranks (tests/CMakeLists.txt: mpi_gas_divided_N).
//
// Every rank steps the whole grid alone (MPI_COMM_SELF) and its slab with
// the others, from the same inputs: a void fraction that varies in space,
// the particles' drag B and S per face, a body's solid fraction and
// velocity (Eqs. 15-17, 21: a disc moving through the gas), each a
// function of the domain's indices, so that a slab's entries, ghost planes
// included, are the whole grid's. After every step the slab's fields,
// gathered on rank 0 (GasHalo::gather), are compared with the whole
// grid's in every stored entry, ghosts included: pressure, density, every
// velocity and mass-flux component, the pressure gradient and the stress
// divergence at the faces (what the particles feel, Eq. 3), the virtual
// force f' and the fluid's velocity (Eqs. 16, 24), the total mass and the
// drive's gradient.
//
// The cases cover every boundary path the slab's edges take: walls (one
// moving), a ramped mass inflow and an outflow, fixed and ramped pressure
// faces, periodic axes with and without the drive, cut along the first
// and the last axis (gravity's: the hydrostatic start counts in domain
// indices), explicit and implicit viscous terms, 2-D and 3-D, shares even
// and uneven.
//
// Then the slabs' state is gathered onto an output mirror of the whole
// grid (frames, checkpoints) and compared, every slab takes its part of
// the whole grid's state read from a checkpoint in memory whose ghost
// planes of grad p, div tau and u_f are zeroed, as ibdem wrote them before
// 2026-12-25 (a resume of an old checkpoint), and both step once more: a
// particle beside a periodic seam would have read zeros there.
//
// Tolerance: 1e-10 of each field's largest value, 10 times tighter than
// the 1e-9 issue 19 asks. The two runs differ only in the order of the
// sums that hypre's Krylov iteration and the drive take over the ranks
// (round-off, ~1e-16 of a sum), which the SIMPLE loop and 8 steps carry
// into the fields; the figure each case reaches is printed.
#include <mpi.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>

#include "ibdem/gas/gas_solver.hpp"
#include "ibdem/parallel/gas_halo.hpp"
#include "ibdem/scene/loader.hpp"
#include "ibdem/util/error.hpp"
#include "ibdem/util/mpi_env.hpp"

using namespace ibdem;

namespace {

constexpr double kTol = 1e-10;

int world_rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}
int world_size() {
  int n = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

std::vector<int> shares(int cells, int ranks, bool uneven) {
  std::vector<int> first(ranks + 1, 0);
  first[ranks] = cells;
  for (int r = 1; r < ranks; ++r) first[r] = uneven ? 2 + (r - 1) * (cells - 2) / (ranks - 1) : r * cells / ranks;
  if (uneven && ranks > 1) first[1] = 2;  // rank 0 the thinnest share a halo allows
  return first;
}

struct Case {
  std::string name;
  int axis = 0;  // the cut axis
  bool uneven = false;
  bool implicit = false;
  bool body = true;
  bool drive = false;
};

// A smooth field of the domain's indices (wrapped along periodic axes, so
// that ghost planes hold the periodic images' values), different per tag.
template <int D>
double field_at(const GasGrid<D>& whole, std::array<int, D> c, int tag) {
  double v = 0;
  for (int a = 0; a < D; ++a) {
    if (whole.periodic[a]) c[a] = ((c[a] % whole.n[a]) + whole.n[a]) % whole.n[a];
    const double x = (c[a] + 0.5) / whole.n[a];
    v += std::sin(2 * M_PI * x * (a + 1) + 0.7 * tag) / (a + 1);
  }
  return v;
}

// An input field on grid g (a slab or the whole), its entries from the
// domain's indices. kind: 0 void fraction, 1 B, 2 S, 3 alpha, 4 U_obj.
template <int D>
std::vector<double> input(const GasGrid<D>& whole, const GasGrid<D>& g, int kind, int comp) {
  std::vector<double> f(g.total);
  for (std::size_t k = 0; k < g.total; ++k) {
    std::array<int, D> c = g.coords(k);
    for (int a = 0; a < D; ++a) c[a] += g.first[a];
    const double s = field_at<D>(whole, c, 3 * kind + comp);
    switch (kind) {
      case 0: f[k] = 0.7 + 0.25 * s / 2; break;           // eps_e in 0.45 .. 0.95
      case 1: f[k] = 2e5 * (1.2 + s / 2); break;          // B, kg/(m^3 s)
      case 2: f[k] = 2e5 * 0.01 * s; break;               // S = B v, v ~ 1 cm/s
      case 3: {                                            // alpha: a disc of radius 0.3 of the domain
        double r2 = 0;
        for (int a = 0; a < D; ++a) {
          const double x = (c[a] + (a == comp ? 0.0 : 0.5)) / whole.n[a] - 0.45;
          r2 += x * x;
        }
        f[k] = 0.5 * (1 - std::tanh((std::sqrt(r2) - 0.3) / 0.05));  // Eq. 27's profile
        break;
      }
      default: f[k] = comp == 0 ? 0.02 : -0.01; break;     // U_obj, m/s
    }
  }
  return f;
}

template <int D>
struct Inputs {
  std::vector<double> eps;
  FaceFields<D> B, S, alpha, U;
  GasStepInput<D> in(bool body) const {
    GasStepInput<D> s{&eps, &B, &S, nullptr, nullptr};
    if (body) {
      s.solid_fraction = &alpha;
      s.object_velocity = &U;
    }
    return s;
  }
};

template <int D>
Inputs<D> inputs(const GasGrid<D>& whole, const GasGrid<D>& g) {
  Inputs<D> in;
  in.eps = input(whole, g, 0, 0);
  for (int a = 0; a < D; ++a) {
    in.B[a] = input(whole, g, 1, a);
    in.S[a] = input(whole, g, 2, a);
    in.alpha[a] = input(whole, g, 3, a);
    in.U[a] = input(whole, g, 4, a);
  }
  return in;
}

// A checkpoint in memory (the gas's save_state / load_state only).
class MemoryState final : public StateWriter, public StateReader {
 public:
  std::map<std::string, std::vector<double>> d;
  std::map<std::string, std::vector<std::int64_t>> i;
  void write(const std::string& n, const std::vector<double>& v, std::size_t) override { d[n] = v; }
  void write(const std::string& n, const std::vector<std::int64_t>& v, std::size_t) override { i[n] = v; }
  void write_text(const std::string&, const std::string&) override {}
  void begin_rows(const std::string&, char, std::size_t, std::size_t) override { throw std::logic_error("rows"); }
  void put_rows(const std::string&, const double*, std::size_t) override {}
  void put_rows(const std::string&, const std::int64_t*, std::size_t) override {}
  void end_rows(const std::string&) override {}
  std::vector<double> read_doubles(const std::string& n, std::size_t) const override { return d.at(n); }
  std::vector<std::int64_t> read_integers(const std::string& n) const override { return i.at(n); }
  std::string read_text(const std::string&) const override { return {}; }
  bool has(const std::string& n) const override { return d.count(n) || i.count(n); }
  [[noreturn]] void fail(const std::string& what) const override { throw InputError("memory: " + what); }
  std::size_t rows(const std::string& n) const override { return d.count(n) ? d.at(n).size() : i.at(n).size(); }
  std::vector<double> read_double_rows(const std::string& n, std::size_t, std::size_t f, std::size_t k) const override {
    const auto& v = d.at(n);
    return {v.begin() + static_cast<std::ptrdiff_t>(f), v.begin() + static_cast<std::ptrdiff_t>(f + k)};
  }
  std::vector<std::int64_t> read_integer_rows(const std::string& n, std::size_t, std::size_t f,
                                              std::size_t k) const override {
    const auto& v = i.at(n);
    return {v.begin() + static_cast<std::ptrdiff_t>(f), v.begin() + static_cast<std::ptrdiff_t>(f + k)};
  }
};

template <int D>
void run_case(const Case& cs, const GasGrid<D>& whole, std::array<GasBoundary, 2 * D> bc, int steps) {
  const int ranks = world_size();
  SystemRanks sr{MPI_COMM_WORLD, cs.axis, shares(whole.n[cs.axis], ranks, cs.uneven)};
  auto halo = std::make_shared<GasHalo<D>>(whole, sr);
  GasSettings s = gas_defaults();
  s.dt = 2e-5;
  s.gravity = {};
  s.gravity[D - 1] = -9.81;
  s.vertical_axis = D - 1;
  s.implicit_viscous = cs.implicit;
  s.interstitial_at_bodies = cs.body;  // Eq. 16's u_f beside the body, as scenes with particles and bodies have it
  s.tolerance = 1e-9;
  s.max_iterations = 60;
  if (cs.drive) {
    s.drive_axis = 0;
    s.drive_velocity = 0.3;
    s.drive_ramp_time = 4 * s.dt;
  }
  GasSolver<D> one(whole, s, bc, cs.body);  // the whole grid on this process alone
  s.linear_ranks = sr;
  GasSolver<D> div(halo, s, bc, cs.body);
  const Inputs<D> in_one = inputs(whole, whole), in_div = inputs(whole, halo->local());
  one.initialize(in_one.eps);
  div.initialize(in_div.eps);
  double worst = 0;
  for (int n = 0; n <= steps; ++n) {
    if (n == steps) {
      // The state onto one whole grid and back, as checkpoints and resumes
      // take it: rank 0's output mirror holds the gathered fields and the
      // figures of the last step; then every slab takes its part of the
      // whole grid's state (one's) and both step once more alike.
      std::unique_ptr<GasSolver<D>> mirror;
      if (world_rank() == 0)
        mirror = std::make_unique<GasSolver<D>>(GasSolver<D>::output_mirror(whole, s, bc, cs.body));
      div.gather_to(mirror.get());
      if (mirror) {
        INFO(cs.name << ": the output mirror");
        CHECK(std::abs(mirror->total_mass() - one.total_mass()) <= 1e-14 * one.total_mass());
        CHECK(mirror->steps() == one.steps());
        CHECK(mirror->last().iterations == one.last().iterations);
        double dp = 0, du = 0, umax = 0;
        for (std::size_t k = 0; k < whole.total; ++k) {
          dp = std::max(dp, std::abs(mirror->pressure()[k] - one.pressure()[k]) / one.pressure()[k]);
          du = std::max(du, std::abs(mirror->velocity(0)[k] - one.velocity(0)[k]));
          umax = std::max(umax, std::abs(one.velocity(0)[k]));
        }
        CHECK(dp <= 1e-14);
        CHECK(du <= kTol * umax);
      }
      // As a checkpoint of ibdem before 2026-12-25 left them: the ghost
      // planes of grad p, div tau and u_f zero (never wrapped); what the
      // particles read beside a periodic seam must come back from the
      // interior when the state is read and parted.
      MemoryState ck;
      one.save_state(ck);
      for (const char* f : {"pressure_gradient", "stress_divergence", "fluid_velocity"})
        for (int a = 0; a < D; ++a) {
          auto& v = ck.d.at(std::string("gas/faces_") + "xyz"[a] + "/" + f);
          if (v.empty()) continue;
          for (std::size_t k = 0; k < whole.total; ++k) {
            const auto c = whole.coords(k);
            for (int b = 0; b < D; ++b)  // the planes a periodic axis would wrap (face n included)
              if (whole.periodic[b] && (c[b] < 0 || c[b] >= whole.n[b])) v[k] = 0;
          }
        }
      GasSolver<D> read = GasSolver<D>::output_mirror(whole, s, bc, cs.body);
      read.load_state(ck);
      div.take_part(read);
      if (cs.body && whole.periodic[cs.axis]) {  // u_f just beyond the seam: the other end's faces
        double worst = 0;
        for (int a = 0; a < D; ++a)
          for (std::size_t k = 0; k < whole.total; ++k) {
            const auto c = whole.coords(k);
            if (c[cs.axis] != -1) continue;
            auto w = c;
            w[cs.axis] += whole.n[cs.axis];
            worst = std::max(worst, std::abs(read.fluid_velocity(a)[k] - one.fluid_velocity(a)[whole.index(w)]));
          }
        CHECK(worst == 0);
      }
    }
    const auto st1 = one.step(in_one.in(cs.body));
    const int it1 = st1.iterations;
    const auto st2 = div.step(in_div.in(cs.body));
    INFO(cs.name << ", step " << n + 1 << (n == steps ? " (after take_part)" : ""));
    CHECK(st2.iterations == it1);  // the same SIMPLE loop
    if (std::getenv("GAS_DIVIDED_DEBUG") && world_rank() == 0)
      std::printf("  step %d: SIMPLE %d/%d, linear %ld/%ld, viscous %ld/%ld\n", n + 1, it1, st2.iterations,
                  st1.linear_iterations, st2.linear_iterations, st1.viscous_iterations, st2.viscous_iterations);
    CHECK(std::abs(div.total_mass() - one.total_mass()) <= 1e-14 * one.total_mass());
    CHECK(std::abs(div.drive_gradient() - one.drive_gradient()) <= kTol * std::max(1.0, std::abs(one.drive_gradient())));
    // A scalar field against its largest value; a vector field (its D
    // components) against the largest magnitude of any component (a small
    // component, e.g. the cross flow, carries the round-off of the large one).
    auto cmp = [&](const char* what, std::vector<const std::vector<double>*> d,
                   std::vector<const std::vector<double>*> w) {
      double scale = 0, diff = 0;
      std::size_t at = 0, comp = 0;
      for (std::size_t c = 0; c < d.size(); ++c) {
        const std::vector<double> g = halo->gather(*d[c]);
        if (world_rank() != 0) continue;
        REQUIRE(g.size() == w[c]->size());
        for (std::size_t k = 0; k < g.size(); ++k) {
          if (std::abs(g[k] - (*w[c])[k]) > diff) {
            diff = std::abs(g[k] - (*w[c])[k]);
            at = k;
            comp = c;
          }
          scale = std::max(scale, std::abs((*w[c])[k]));
        }
      }
      if (world_rank() != 0) return;
      const double e = diff / (scale > 0 ? scale : 1.0);
      worst = std::max(worst, e);
      if (std::getenv("GAS_DIVIDED_DEBUG")) {
        const auto c = whole.coords(at);
        std::printf("    %s %.2e at component %zu, cell", what, e, comp);
        for (int a = 0; a < D; ++a) std::printf(" %d", c[a]);
        std::printf("\n");
      }
      INFO(what << ": " << e);
      CHECK(e <= kTol);
    };
    cmp("pressure", {&div.pressure()}, {&one.pressure()});
    cmp("density", {&div.density()}, {&one.density()});
    auto vec = [&](auto get, const GasSolver<D>& g) {
      std::vector<const std::vector<double>*> v;
      for (int a = 0; a < D; ++a) v.push_back(&get(g, a));
      return v;
    };
    auto both = [&](const char* what, auto get) { cmp(what, vec(get, div), vec(get, one)); };
    both("velocity", [](const GasSolver<D>& g, int a) -> const std::vector<double>& { return g.velocity(a); });
    both("mass flux", [](const GasSolver<D>& g, int a) -> const std::vector<double>& { return g.mass_flux(a); });
    both("pressure gradient",
         [](const GasSolver<D>& g, int a) -> const std::vector<double>& { return g.pressure_gradient(a); });
    both("stress divergence",
         [](const GasSolver<D>& g, int a) -> const std::vector<double>& { return g.stress_divergence(a); });
    both("fluid velocity",
         [](const GasSolver<D>& g, int a) -> const std::vector<double>& { return g.fluid_velocity(a); });
    if (cs.body)
      both("virtual force", [](const GasSolver<D>& g, int a) -> const std::vector<double>& { return g.virtual_force(a); });
  }
  if (world_rank() == 0)
    std::printf("%s on %d ranks: %d steps, largest difference %.2e of a field's largest\n", cs.name.c_str(), ranks,
                steps, worst);
}

GasBoundary face(GasFace t) {
  GasBoundary b;
  b.type = t;
  return b;
}

}  // namespace

TEST_CASE("a 2-D gas divided into slabs steps as the whole grid: walls, inflow, outflow, a moving body", "[mpi][gas]") {
  ensure_mpi();
  const GasGrid<2> whole({16, 20}, {0.0, 0.0}, {0.004, 0.005}, {false, false}, 1e-4);
  std::array<GasBoundary, 4> bc{face(GasFace::Wall), face(GasFace::Wall), face(GasFace::MassInflow),
                                face(GasFace::Outflow)};
  bc[1].wall_velocity = {0.0, 0.05, 0.0};  // the right wall slides upwards
  bc[2].velocity = 0.2;
  bc[2].ramp_time = 6e-5;
  for (bool implicit : {false, true})
    for (int axis : {0, 1})
      for (bool uneven : {false, true}) {
        Case cs{std::string("2-D walled, cut along ") + "xy"[axis] + (uneven ? ", uneven" : ", even") +
                    (implicit ? ", implicit viscous" : ""),
                axis, uneven, implicit, true, false};
        run_case<2>(cs, whole, bc, 8);
      }
}

TEST_CASE("a 2-D gas periodic along the cut steps as the whole grid: the drive's sums over the ranks",
          "[mpi][gas]") {
  ensure_mpi();
  const GasGrid<2> whole({20, 12}, {0.0, 0.0}, {0.005, 0.003}, {true, false}, 1e-4);
  std::array<GasBoundary, 4> bc{face(GasFace::Periodic), face(GasFace::Periodic), face(GasFace::Wall),
                                face(GasFace::Wall)};
  for (bool body : {false, true})
    for (bool uneven : {false, true}) {
      Case cs{std::string("2-D periodic x, drive, cut along x") + (uneven ? ", uneven" : "") +
                  (body ? ", body" : ""),
              0, uneven, true, body, true};
      run_case<2>(cs, whole, bc, 8);
    }
}

TEST_CASE("a 3-D gas divided into slabs steps as the whole grid: pressure faces, periodic axis", "[mpi][gas]") {
  ensure_mpi();
  const GasGrid<3> whole({9, 8, 12}, {0.0, 0.0, 0.0}, {0.0018, 0.0016, 0.0024}, {true, false, false}, 1.0);
  std::array<GasBoundary, 6> bc{face(GasFace::Periodic), face(GasFace::Periodic), face(GasFace::Wall),
                                face(GasFace::Slip),     face(GasFace::Pressure), face(GasFace::Pressure)};
  bc[4].pressure = 101325.0 + 2.0;  // a ramped 2 Pa push upwards
  bc[4].ramp_time = 1e-4;
  bc[5].pressure = 101325.0;
  for (int axis : {0, 2}) {
    if (whole.n[axis] < 2 * world_size()) continue;
    Case cs{std::string("3-D, cut along ") + "xyz"[axis], axis, axis == 2, true, true, false};
    run_case<3>(cs, whole, bc, 6);
  }
}

TEST_CASE("a divided gas refuses the bicgstab solver, naming it", "[mpi][gas]") {
  ensure_mpi();
  if (world_size() < 2) return;  // one share is the whole grid: nothing divided
  const GasGrid<2> whole({16, 8}, {0.0, 0.0}, {0.004, 0.002}, {true, false}, 1e-4);
  SystemRanks sr{MPI_COMM_WORLD, 0, shares(16, world_size(), false)};
  auto halo = std::make_shared<GasHalo<2>>(whole, sr);
  GasSettings s = gas_defaults();
  s.dt = 1e-5;
  s.linear_solver = LinearSolverKind::Bicgstab;
  s.linear_ranks = sr;
  std::array<GasBoundary, 4> bc{face(GasFace::Periodic), face(GasFace::Periodic), face(GasFace::Wall),
                                face(GasFace::Wall)};
  try {
    GasSolver<2> g(halo, s, bc);
    FAIL("accepted");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("bicgstab") != std::string::npos);
  }
}
