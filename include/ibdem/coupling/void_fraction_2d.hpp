#pragma once
// How a 2-D bed's void fraction is taken (issue 21; docs/gas.md). The
// particles of a 2-D scene are spheres moving in a plane; the gas needs a
// void fraction, and the paper does not say which it used:
// - "slab": the spheres' volume in a slab one [domain] depth thick (Eq. 14
//   with V_cell = area x depth); a slab one diameter deep packs at 0.44.
// - "hoomans": the discs' area fraction in the plane turned into a 3-D
//   value, eps = 1 - 2 / sqrt(pi sqrt 3) (1 - eps_2d)^(3/2) (Hoomans,
//   Kuipers, Briels & van Swaaij 1996, Chem. Eng. Sci. 51: 99-118), which
//   maps hexagonal close packing of discs (eps_2d = 0.0931) onto that of
//   spheres (0.2595).
// Entered through this table (scene key [gas] void_fraction_2d).
#include <cmath>
#include <string>
#include <vector>

#include "ibdem/util/model_table.hpp"

namespace ibdem::void2d {

enum class Model { Slab, Hoomans };

using Entry = ChoiceRow<Model>;

inline const std::vector<Entry>& models() {
  static const std::vector<Entry> t = {
      {"slab", Model::Slab, "sphere volume in a slab [domain] depth thick (Eq. 14)"},
      {"hoomans", Model::Hoomans, "disc area fraction turned 3-D (Hoomans et al. 1996)"},
  };
  return t;
}

// Hoomans et al. (1996): the 3-D void fraction of a 2-D one.
inline double hoomans(double eps_2d) {
  const double solid = std::max(0.0, 1 - eps_2d);
  return 1 - 2 / std::sqrt(M_PI * std::sqrt(3.0)) * std::pow(solid, 1.5);
}

}  // namespace ibdem::void2d
