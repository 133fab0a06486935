#pragma once
// How particles and gas exchange volume and drag in cells an immersed body
// shares (issue 21, item 3; docs/gas.md "Coupling next to bodies"):
// - "fluid": each particle's hat weights are multiplied by the fluid part
//   (1 - alpha) of each cell and face and renormalised, so no particle
//   volume lands in solid; the real void fraction of Eq. 20 is then that
//   of the fluid part, and the particles feel Eq. 16's interstitial gas
//   velocity u_f = (eps_e u - alpha U_obj) / (eps_e - alpha).
// - "cell": 0.4's coupling: plain hat weights over whole cells, u_f the
//   flux without the body G* / (eps_e rho).
// Entered through this table (scene key [gas] coupling_at_bodies).
#include <vector>

#include "ibdem/util/model_table.hpp"

namespace ibdem::atbodies {

enum class Model { Fluid, Cell };

using Entry = ChoiceRow<Model>;

inline const std::vector<Entry>& models() {
  static const std::vector<Entry> t = {
      {"fluid", Model::Fluid, "particle volume and drag in the fluid part of each cell; Eq. 16's interstitial velocity"},
      {"cell", Model::Cell, "0.4's: hat weights over whole cells, the gas velocity without the body"},
  };
  return t;
}

}  // namespace ibdem::atbodies
