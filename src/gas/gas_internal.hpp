#pragma once
// Pieces shared by the gas solver's source files.
#include "ibdem/gas/gas_solver.hpp"

namespace ibdem {
namespace detail {

using ::ibdem::for_each_in_plane;  // gas/grid.hpp

}  // namespace detail

}  // namespace ibdem
