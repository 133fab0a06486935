cmake_minimum_required(VERSION 3.25)
project(ibdem VERSION 0.5.0 LANGUAGES C CXX
        DESCRIPTION "DEM-CFD with an immersed boundary method (Guo, Wu & Thornton 2013)")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(IBDEM_NATIVE "Optimise for the build machine's CPU (-march=native)" OFF)
option(IBDEM_TESTS "Build the test suite" ON)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_compile_options(-O3 -fno-math-errno)
endif()
if(IBDEM_NATIVE)
  add_compile_options(-march=native)
endif()

# Every dependency comes from Debian 12 packages (scripts/install-deps.sh);
# nothing is downloaded at build time.
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus 3 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(CGAL 5.5 REQUIRED)
# MPI (OpenMPI) and hypre's structured multigrid for the gas's linear systems.
find_package(MPI REQUIRED COMPONENTS CXX)
find_path(HYPRE_INCLUDE_DIR HYPRE_struct_ls.h PATH_SUFFIXES hypre REQUIRED)
find_library(HYPRE_LIBRARY HYPRE REQUIRED)
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML FiltersCore
             RenderingCore RenderingOpenGL2 RenderingAnnotation RenderingFreeType IOImage FiltersSources
             ChartsCore RenderingContext2D RenderingContextOpenGL2)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
if(IBDEM_TESTS)
  find_package(Catch2 2 REQUIRED)
endif()

configure_file(include/ibdem/version.hpp.in ${CMAKE_BINARY_DIR}/generated/ibdem/version.hpp @ONLY)

# The simulation core: scene schema, DEM, gas, coupling, probes. No VTK, no HDF5.
file(GLOB_RECURSE IBDEM_CORE_SOURCES CONFIGURE_DEPENDS
     src/scene/*.cpp src/dem/*.cpp src/gas/*.cpp src/coupling/*.cpp src/ibm/*.cpp src/probes/*.cpp
     src/parallel/*.cpp)
add_library(ibdem_core STATIC ${IBDEM_CORE_SOURCES})
target_include_directories(ibdem_core PUBLIC include ${CMAKE_BINARY_DIR}/generated
                           PRIVATE ${OSMESA_INCLUDE_DIRS})
target_link_libraries(ibdem_core PUBLIC OpenMP::OpenMP_CXX tomlplusplus::tomlplusplus
                      Eigen3::Eigen MPI::MPI_CXX PRIVATE ${HYPRE_LIBRARY})
target_include_directories(ibdem_core PRIVATE ${HYPRE_INCLUDE_DIR})

# Output for ParaView (VTK XML) and checkpoints (HDF5).
file(GLOB_RECURSE IBDEM_IO_SOURCES CONFIGURE_DEPENDS src/io/*.cpp)
add_library(ibdem_io STATIC ${IBDEM_IO_SOURCES})
target_include_directories(ibdem_io PUBLIC include ${CMAKE_BINARY_DIR}/generated
                           PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(ibdem_io PUBLIC ibdem_core VTK::CommonCore VTK::CommonDataModel VTK::IOXML
                      PRIVATE VTK::FiltersCore ${HDF5_C_LIBRARIES} CGAL::CGAL)

# Geometry: analytic shapes, STL surfaces through CGAL, distance grids.
file(GLOB_RECURSE IBDEM_GEOMETRY_SOURCES CONFIGURE_DEPENDS src/geometry/*.cpp)
add_library(ibdem_geometry STATIC ${IBDEM_GEOMETRY_SOURCES})
target_include_directories(ibdem_geometry PUBLIC include ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(ibdem_geometry PUBLIC ibdem_core PRIVATE CGAL::CGAL)

# The commands: simulation set-up, the run loop, check, progress.
file(GLOB_RECURSE IBDEM_APP_SOURCES CONFIGURE_DEPENDS src/app/*.cpp)
add_library(ibdem_app STATIC ${IBDEM_APP_SOURCES})
target_link_libraries(ibdem_app PUBLIC ibdem_io ibdem_geometry ibdem_core)

# Headless renders (docs/rendering.md): the only targets that link OpenGL.
# ibdem_render_frames draws frames on whatever context the executable
# provides; ibdem_render adds the OSMesa one. OSMesa comes first among the
# link libraries so that libOSMesa precedes libGL/libOpenGL in the binary's
# NEEDED list, and the GLX entry points that GLEW asks for are answered by
# the binary itself (glx_shim.cpp).
find_package(VTK 9.1 REQUIRED COMPONENTS FiltersCore IOOggTheora)
set(IBDEM_RENDER_MODULES VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingAnnotation
    VTK::RenderingFreeType VTK::IOImage VTK::FiltersSources VTK::FiltersCore VTK::IOOggTheora
    VTK::ChartsCore VTK::RenderingContext2D VTK::RenderingContextOpenGL2)
file(GLOB_RECURSE IBDEM_RENDER_SOURCES CONFIGURE_DEPENDS src/render/*.cpp)
list(FILTER IBDEM_RENDER_SOURCES EXCLUDE REGEX "/(offscreen_context|egl_context|egl_main|glx_shim)\\.cpp$")
add_library(ibdem_render_frames STATIC ${IBDEM_RENDER_SOURCES})
target_include_directories(ibdem_render_frames PUBLIC include ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(ibdem_render_frames PUBLIC ibdem_core
                      PRIVATE ${IBDEM_RENDER_MODULES} VTK::IOXML VTK::CommonDataModel)
# An object library: its objects go into the executable whether or not
# anything names them (GLEW looks the shim up at run time).
add_library(ibdem_render OBJECT src/render/offscreen_context.cpp src/render/glx_shim.cpp)
target_link_libraries(ibdem_render PUBLIC PkgConfig::OSMESA ibdem_render_frames)
set(IBDEM_GLX_SHIM glXGetProcAddressARB glXGetProcAddress glXGetCurrentDisplay glXQueryVersion glXGetClientString)
foreach(sym ${IBDEM_GLX_SHIM})
  target_link_options(ibdem_render INTERFACE "LINKER:--export-dynamic-symbol=${sym}")
endforeach()
# `ibdem render --backend egl` runs ibdem-render-egl (built beside ibdem):
# glvnd's libOpenGL and libEGL instead of OSMesa, Mesa's surfaceless platform.
# scripts/install-deps.sh installs EGL: a build without it is an error
# unless asked for (-DIBDEM_EGL=OFF), so that its tests never skip silently.
option(IBDEM_EGL "Build the EGL render back end (ibdem-render-egl)" ON)
if(IBDEM_EGL)
  find_package(OpenGL COMPONENTS OpenGL EGL)
  if(NOT (OpenGL_EGL_FOUND AND TARGET OpenGL::OpenGL))
    message(FATAL_ERROR "IBDEM_EGL: EGL and glvnd's libOpenGL not found (scripts/install-deps.sh installs "
                        "libegl-dev libopengl-dev libegl-mesa0); or configure with -DIBDEM_EGL=OFF")
  endif()
endif()
if(IBDEM_EGL)
  add_executable(ibdem-render-egl src/render/egl_main.cpp src/render/egl_context.cpp src/render/glx_shim.cpp)
  target_link_libraries(ibdem-render-egl PRIVATE OpenGL::OpenGL OpenGL::EGL ibdem_render_frames)
  foreach(sym ${IBDEM_GLX_SHIM})
    target_link_options(ibdem-render-egl PRIVATE "LINKER:--export-dynamic-symbol=${sym}")
  endforeach()
  vtk_module_autoinit(TARGETS ibdem-render-egl MODULES ${IBDEM_RENDER_MODULES})
endif()

add_executable(ibdem src/main.cpp)
target_link_libraries(ibdem PRIVATE PkgConfig::OSMESA ibdem_render ibdem_app)
vtk_module_autoinit(TARGETS ibdem ibdem_io ibdem_app MODULES VTK::CommonCore VTK::CommonDataModel VTK::IOXML
                    VTK::FiltersCore)
vtk_module_autoinit(TARGETS ibdem ibdem_render ibdem_render_frames MODULES ${IBDEM_RENDER_MODULES})
if(TARGET ibdem-render-egl)
  add_dependencies(ibdem ibdem-render-egl)
endif()

add_subdirectory(bench)

if(IBDEM_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
