// Versions of the libraries ibdem is built on (`ibdem --version`).
#include <CGAL/version.h>
#include <H5public.h>
#include <vtkVersion.h>

#include <Eigen/Core>
#include <string>
#include <toml++/toml.h>

#include "ibdem/version.hpp"

namespace ibdem {

std::string library_versions() {
  unsigned maj = 0, min = 0, rel = 0;
  H5get_libversion(&maj, &min, &rel);
  return std::string("VTK ") + vtkVersion::GetVTKVersion() + ", CGAL " + CGAL_VERSION_STR + ", HDF5 " +
         std::to_string(maj) + "." + std::to_string(min) + "." + std::to_string(rel) + ", Eigen " +
         std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
         std::to_string(EIGEN_MINOR_VERSION) + ", toml++ " + std::to_string(TOML_LIB_MAJOR) + "." +
         std::to_string(TOML_LIB_MINOR) + "." + std::to_string(TOML_LIB_PATCH);
}

}  // namespace ibdem
