#pragma once
// The drag laws ([gas] drag): one file each, one entry each in the table
// below (util/model_table.hpp). A law is a struct with `name`, `help` and
//   static double beta(rho, mu, d, eps, slip)
// giving the particle's drag eps f_d = beta (u - v) of Eq. 3 (kg/s) at the
// gas density rho, viscosity mu, diameter d, void fraction eps and
// interstitial slip |u - v|. The scene names one; it is resolved once at
// set-up into a DragModel and visited once per gas step, never per particle.
// docs/architecture.md: adding a law.
#include <string_view>
#include <variant>

#include "ibdem/coupling/drag/beetstra.hpp"
#include "ibdem/coupling/drag/di_felice.hpp"
#include "ibdem/coupling/drag/gidaspow.hpp"
#include "ibdem/util/model_table.hpp"

namespace ibdem::drag {

using DragModel = std::variant<DiFelice, Gidaspow, Beetstra>;  // the table: one entry per law

inline const ModelRows<DragModel>& drag_laws() { return model_rows<DragModel>(); }
inline const ModelRow<DragModel>* find_drag_law(std::string_view name) { return find_model<DragModel>(name); }
inline const char* name_of(const DragModel& m) { return model_name(m); }

// beta of the model's law (set-up and reports; the coupling visits the law
// once per step instead).
inline double beta(const DragModel& m, double rho, double mu, double d, double eps, double slip) {
  return std::visit([&](const auto& law) { return law.beta(rho, mu, d, eps, slip); }, m);
}

// The time-step limit a drag law sets: a drag held over a gas step must not
// overshoot, so the gas step stays below the drag relaxation time m / beta of
// a particle at rest in a packed bed (eps = 0.4), where beta is largest.
inline double relaxation_time(const DragModel& m, double mass, double rho, double mu, double d,
                              double packed_eps = 0.4) {
  return mass / beta(m, rho, mu, d, packed_eps, 0.0);
}

}  // namespace ibdem::drag
