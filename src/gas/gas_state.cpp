// The gas's part of a checkpoint (gas_solver.hpp save_state/load_state):
// every field that carries from one step to the next, in storage order with
// the ghosts (written with its grid shape), and the pressure solver's warm
// start.
#include <string>

#include "gas_internal.hpp"

namespace ibdem {

// f(name, field, needs_body) for each field (Self: the solver, const or not).
template <int D>
template <typename Self, typename F>
void GasSolver<D>::for_each_state_field(Self& g, F&& f) {
  f("gas/pressure", g.p_, false); f("gas/density", g.rho_, false);
  f("gas/void_fraction", g.eps_, false); f("gas/void_fraction_old", g.eps_old_, false);
  f("gas/mass", g.mass_, false); f("gas/mass_old", g.mass_old_, false);
  f("gas/pressure_star", g.pstar_, false); f("gas/residual", g.resid_, false);
  for (int a = 0; a < D; ++a) {
    const std::string at = std::string("gas/faces_") + "xyz"[a] + "/";
    f(at + "velocity", g.u_[a], false); f(at + "mass_flux", g.G_[a], false);
    f(at + "mass_flux_old", g.Gn_[a], false); f(at + "momentum_terms", g.H_[a], false);
    f(at + "pressure_gradient", g.gradp_[a], false); f(at + "stress_divergence", g.divtau_[a], false);
    f(at + "drag_factor", g.dfac_[a], false);
    f(at + "virtual_force", g.fprime_[a], true); f(at + "fluid_velocity", g.uf_[a], true);
  }
}

template <int D>
void GasSolver<D>::save_state(StateWriter& w) const {
  // Grid shapes for readers of the file: every field on the ghosted index
  // space (grid.hpp), the warm start on the interior cells only.
  StateWriter::GridShape full, inner;
  for (int a = 0; a < D; ++a) {
    full.dims.push_back(static_cast<std::size_t>(g_.m[a]));
    inner.dims.push_back(static_cast<std::size_t>(g_.n[a]));
  }
  full.ghost = GasGrid<D>::kGhost;
  inner.location = "cell centres";
  for_each_state_field(*this, [&](const std::string& name, const std::vector<double>& f, bool) {
    StateWriter::GridShape s = full;
    const auto faces = name.find("/faces_");
    s.location = faces == std::string::npos
                     ? "cell centres"
                     : std::string(1, name[faces + 7]) + " faces (index i: the face on the lower side of cell i)";
    if (f.empty()) s = {{0}, 0, s.location};  // a body field of a scene without bodies
    w.grid(name, f, s);
  });
  w.scalar("gas/drive_gradient", drive_dpdx_);
  w.integer("gas/steps", static_cast<std::int64_t>(steps_));
  w.array("gas/last_step", std::vector<double>{static_cast<double>(stats_.iterations), stats_.residual,
                                               static_cast<double>(stats_.linear_iterations), stats_.max_cfl});
  w.grid("gas/linear_warm_start", pwarm_, inner);
}

template <int D>
void GasSolver<D>::load_state(const StateReader& r) {
  const std::size_t T = g_.total;
  const bool ibm = bodies_;
  for_each_state_field(*this, [&](const std::string& name, std::vector<double>& f, bool needs_body) {
    r.array(name, f, needs_body && !ibm ? 0 : T);
  });
  drive_dpdx_ = r.scalar("gas/drive_gradient");
  steps_ = static_cast<std::uint64_t>(r.integer("gas/steps"));
  std::vector<double> st;
  r.array("gas/last_step", st, 4);
  stats_.iterations = static_cast<int>(st[0]);
  stats_.residual = st[1];
  stats_.linear_iterations = static_cast<long>(st[2]);
  stats_.max_cfl = st[3];
  r.array("gas/linear_warm_start", pwarm_, cells_.size());
  initialized_ = true;
}

template void GasSolver<2>::save_state(StateWriter&) const;
template void GasSolver<3>::save_state(StateWriter&) const;
template void GasSolver<2>::load_state(const StateReader&);
template void GasSolver<3>::load_state(const StateReader&);

}  // namespace ibdem
