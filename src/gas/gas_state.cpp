// The gas's part of a checkpoint (gas_solver.hpp save_state/load_state):
// every field that carries from one step to the next, in storage order with
// the ghosts (written with its grid shape), and the pressure solver's warm
// start.
#include <algorithm>
#include <iterator>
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
  wrap_particle_fields();  // a checkpoint before 2026-12-25 left these ghost planes unwrapped
}

namespace {

// Whether a state field's name ends in one of `last` (its part after the last '/').
template <std::size_t N>
bool named(const std::string& name, const char* const (&last)[N]) {
  const std::string l = name.substr(name.rfind('/') + 1);
  return std::find(std::begin(last), std::end(last), l) != std::end(last);
}

// What probes and frames read; what a step fills beyond a cut.
constexpr const char* kOutput[] = {"pressure",  "density",           "void_fraction",     "mass",
                                   "velocity",  "mass_flux",         "pressure_gradient", "stress_divergence",
                                   "virtual_force", "fluid_velocity"};
constexpr const char* kFilled[] = {"pressure",      "density",  "void_fraction", "void_fraction_old",
                                   "pressure_star", "velocity", "mass_flux",     "mass_flux_old"};

}  // namespace

template <int D>
void GasSolver<D>::gather_to(GasSolver* whole, bool all) const {
  std::vector<std::vector<double>*> into;
  if (whole)
    for_each_state_field(*whole, [&](const std::string&, std::vector<double>& f, bool) { into.push_back(&f); });
  std::size_t k = 0;
  for_each_state_field(*this, [&](const std::string& name, const std::vector<double>& f, bool) {
    const std::size_t at = k++;
    if (!all && !named(name, kOutput)) return;  // the same on every rank: the names are
    std::vector<double> g = f.empty() ? f : slab_ ? slab_->gather(f) : f;  // a body field without bodies: empty
    if (whole) *into[at] = std::move(g);
  });
  if (whole) {
    whole->drive_dpdx_ = drive_dpdx_;
    whole->steps_ = steps_;
    whole->stats_ = stats_;
    whole->initialized_ = initialized_;
  }
  if (!all) return;
  // The warm start (one value per interior cell, in storage order) through a cell field.
  std::vector<double> w(g_.total, 0.0);
  for (std::size_t r = 0; r < cells_.size(); ++r) w[cells_[r]] = pwarm_[r];
  if (slab_) w = slab_->gather(w);
  if (!whole) return;
  for (std::size_t r = 0; r < whole->cells_.size(); ++r) whole->pwarm_[r] = w[whole->cells_[r]];
}

template <int D>
void GasSolver<D>::take_part(const GasSolver& whole) {
  std::vector<const std::vector<double>*> from;
  for_each_state_field(whole, [&](const std::string&, const std::vector<double>& f, bool) { from.push_back(&f); });
  std::size_t k = 0;
  for_each_state_field(*this, [&](const std::string&, std::vector<double>& f, bool) {
    const std::vector<double>& w = *from[k++];
    f = w.empty() ? w : slab_ ? slab_->part(w) : w;
  });
  std::vector<double> w(whole.g_.total, 0.0);
  for (std::size_t r = 0; r < whole.cells_.size(); ++r) w[whole.cells_[r]] = whole.pwarm_[r];
  if (slab_) w = slab_->part(w);
  for (std::size_t r = 0; r < cells_.size(); ++r) pwarm_[r] = w[cells_[r]];
  drive_dpdx_ = whole.drive_dpdx_;
  steps_ = whole.steps_;
  stats_ = whole.stats_;
  initialized_ = whole.initialized_;
  // The planes beyond a cut from the neighbour's interior, whatever the
  // whole grid held in its own ghosts there (a checkpoint of ibdem before
  // 2026-12-25 leaves u_f, grad p and div tau unwrapped beyond a periodic
  // end: a particle beside the seam would read zeros). Collective.
  for_each_state_field(*this, [&](const std::string& name, std::vector<double>& f, bool) {
    if (!f.empty() && named(name, kFilled)) fill_slab(f);
  });
  wrap_particle_fields();
}

template void GasSolver<2>::gather_to(GasSolver<2>*, bool) const;
template void GasSolver<3>::gather_to(GasSolver<3>*, bool) const;
template void GasSolver<2>::take_part(const GasSolver<2>&);
template void GasSolver<3>::take_part(const GasSolver<3>&);
template void GasSolver<2>::save_state(StateWriter&) const;
template void GasSolver<3>::save_state(StateWriter&) const;
template void GasSolver<2>::load_state(const StateReader&);
template void GasSolver<3>::load_state(const StateReader&);

}  // namespace ibdem
