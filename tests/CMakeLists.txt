# Tests in tiers (docs/style.md): unit (tiny), verification (analytic and
# literature numbers, data under verification/data with their sources).
# Slow ones carry the ctest label "validation" and stay out of .ci/run's
# default selection.
add_library(ibdem_test_main STATIC test_main.cpp)
target_link_libraries(ibdem_test_main PUBLIC Catch2::Catch2)

function(ibdem_test name)
  cmake_parse_arguments(T "NO_CTEST" "LABEL;TIMEOUT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ibdem_core ibdem_test_main ${T_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
      IBDEM_EGL_BUILT=$<BOOL:${IBDEM_EGL}>
      IBDEM_BINARY="$<TARGET_FILE:ibdem>"
      IBDEM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}"
      IBDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(T_NO_CTEST)  # run by tests of its own (under mpirun)
    return()
  endif()
  add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set(label ${T_LABEL})
  if(NOT label)
    set(label default)
  endif()
  set_tests_properties(${name} PROPERTIES LABELS ${label})
  if(T_TIMEOUT)
    set_tests_properties(${name} PROPERTIES TIMEOUT ${T_TIMEOUT})
  endif()
endfunction()

ibdem_test(unit_contact_law SOURCES unit/contact_law.cpp)
ibdem_test(unit_resolved_text SOURCES unit/resolved_text.cpp)
ibdem_test(unit_void_fraction_2d SOURCES unit/void_fraction_2d.cpp)
ibdem_test(unit_real_void_fraction_floor SOURCES unit/real_void_fraction_floor.cpp)
ibdem_test(unit_neighbor_list SOURCES unit/neighbor_list.cpp)
ibdem_test(unit_contact_sums SOURCES unit/contact_sums.cpp)
ibdem_test(unit_drag_laws SOURCES unit/drag_laws.cpp)
ibdem_test(unit_velocity_histogram SOURCES unit/velocity_histogram.cpp)
ibdem_test(unit_struct_system SOURCES unit/struct_system.cpp)
ibdem_test(regression_scene_errors SOURCES regression/scene_errors.cpp)
add_dependencies(regression_scene_errors ibdem)
ibdem_test(verification_chung_ooi SOURCES verification/chung_ooi.cpp)
ibdem_test(verification_rolling SOURCES verification/rolling.cpp)
ibdem_test(verification_rolling_resistance SOURCES verification/rolling_resistance.cpp)
ibdem_test(verification_hooke_impact SOURCES verification/hooke_impact.cpp)
ibdem_test(verification_energy SOURCES verification/energy_conservation.cpp TIMEOUT 600)
ibdem_test(verification_threads SOURCES verification/thread_consistency.cpp)
ibdem_test(regression_run_outputs SOURCES regression/run_outputs.cpp)
ibdem_test(unit_progress SOURCES unit/progress.cpp LIBS ibdem_app)
add_dependencies(regression_run_outputs ibdem)
ibdem_test(unit_vtk_output SOURCES unit/vtk_output.cpp LIBS ibdem_io ibdem_geometry)
vtk_module_autoinit(TARGETS unit_vtk_output MODULES VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
ibdem_test(verification_gas_channel SOURCES verification/gas_channel_flows.cpp TIMEOUT 600)
ibdem_test(unit_gas_boundaries SOURCES unit/gas_boundaries.cpp)
ibdem_test(verification_gas_particle_exchange SOURCES verification/gas_particle_exchange.cpp TIMEOUT 600)
ibdem_test(verification_coupling_at_bodies SOURCES verification/coupling_at_bodies.cpp TIMEOUT 300)
ibdem_test(verification_bed_on_plate SOURCES verification/bed_on_plate.cpp LIBS ibdem_io TIMEOUT 600)
add_dependencies(verification_bed_on_plate ibdem)
ibdem_test(verification_settling_sphere SOURCES verification/settling_sphere.cpp LIBS ibdem_app TIMEOUT 900)
ibdem_test(verification_packed_bed SOURCES verification/packed_bed.cpp LIBS ibdem_app TIMEOUT 900)
ibdem_test(verification_settle_damping SOURCES verification/settle_damping.cpp LIBS ibdem_app TIMEOUT 300)
ibdem_test(validation_fluidization SOURCES validation/fluidization.cpp LABEL validation TIMEOUT 7200 LIBS ibdem_io)
add_dependencies(validation_fluidization ibdem)
vtk_module_autoinit(TARGETS validation_fluidization MODULES VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
ibdem_test(unit_solid_fraction SOURCES unit/solid_fraction.cpp LIBS ibdem_geometry)
ibdem_test(verification_ibm_momentum SOURCES verification/ibm_momentum.cpp LIBS ibdem_geometry)
ibdem_test(regression_stl_import SOURCES regression/stl_import.cpp LIBS ibdem_geometry)
add_dependencies(regression_stl_import ibdem)
ibdem_test(verification_signed_distance SOURCES verification/signed_distance.cpp LIBS ibdem_app ibdem_geometry TIMEOUT 600)
ibdem_test(verification_free_body_settling SOURCES verification/free_body_settling.cpp LIBS ibdem_geometry LABEL validation TIMEOUT 1800)
ibdem_test(unit_body_contact SOURCES unit/body_contact.cpp LIBS ibdem_geometry)
ibdem_test(verification_rotating_couette SOURCES verification/rotating_couette.cpp LIBS ibdem_geometry TIMEOUT 900)
ibdem_test(verification_ibm_pipe_flow SOURCES verification/ibm_pipe_flow.cpp LIBS ibdem_geometry TIMEOUT 900)
ibdem_test(verification_ibm_pipe_inflow SOURCES verification/ibm_pipe_inflow.cpp LIBS ibdem_geometry TIMEOUT 900)
ibdem_test(verification_ibm_closed_box SOURCES verification/ibm_closed_box.cpp LIBS ibdem_geometry TIMEOUT 900)
ibdem_test(validation_cylinder_re40 SOURCES validation/cylinder_re40.cpp LIBS ibdem_geometry LABEL validation TIMEOUT 7200)
ibdem_test(unit_body_probes SOURCES unit/body_probes.cpp LIBS ibdem_geometry)
ibdem_test(regression_render SOURCES regression/render.cpp LIBS VTK::IOImage VTK::CommonDataModel)
add_dependencies(regression_render ibdem)
ibdem_test(unit_restart SOURCES restart/restart.cpp LIBS ibdem_io TIMEOUT 600)
add_dependencies(unit_restart ibdem)
ibdem_test(regression_quick_scenes SOURCES regression/quick_scenes.cpp TIMEOUT 900 LIBS VTK::IOXML VTK::CommonDataModel)
vtk_module_autoinit(TARGETS regression_quick_scenes MODULES VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
add_dependencies(regression_quick_scenes ibdem)
ibdem_test(regression_plots SOURCES regression/plots.cpp LIBS VTK::IOImage VTK::CommonDataModel)
add_dependencies(regression_plots ibdem)
ibdem_test(stability SOURCES stability/stability.cpp LABEL stability TIMEOUT 600)
add_dependencies(stability ibdem)
ibdem_test(regression_render_frame_content SOURCES regression/render_frame_content.cpp LIBS VTK::IOImage VTK::CommonDataModel)
add_dependencies(regression_render_frame_content ibdem)
ibdem_test(regression_render_3d SOURCES regression/render_3d.cpp LIBS VTK::IOImage VTK::CommonDataModel)
add_dependencies(regression_render_3d ibdem)
ibdem_test(regression_render_movie SOURCES regression/render_movie.cpp LIBS VTK::IOImage VTK::CommonDataModel)
add_dependencies(regression_render_movie ibdem)
ibdem_test(regression_render_during_run SOURCES regression/render_during_run.cpp LIBS VTK::IOImage VTK::CommonDataModel)
add_dependencies(regression_render_during_run ibdem)
ibdem_test(regression_render_baselines SOURCES regression/render_baselines.cpp LIBS VTK::IOImage VTK::CommonDataModel)
add_dependencies(regression_render_baselines ibdem)
if(TARGET ibdem-render-egl)
  ibdem_test(regression_render_egl SOURCES regression/render_egl.cpp LIBS VTK::IOImage VTK::CommonDataModel)
  add_dependencies(regression_render_egl ibdem ibdem-render-egl)
endif()
ibdem_test(regression_study SOURCES regression/study.cpp LIBS ibdem_app)
add_dependencies(regression_study ibdem)

# The analysis tools of docs/results.md (plain Python 3) on arrangements
# whose answers are known.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME tools_segregation_analysis
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/segregation_analysis_test.py
                 $<TARGET_FILE:ibdem> ${PROJECT_SOURCE_DIR}
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(tools_segregation_analysis PROPERTIES LABELS default TIMEOUT 300)
add_test(NAME tools_tilt_analysis
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/tilt_analysis_test.py ${PROJECT_SOURCE_DIR})
set_tests_properties(tools_tilt_analysis PROPERTIES LABELS default TIMEOUT 120)
# docs/checkpoints.md's h5py example on a fresh checkpoint: with Debian's
# python3-h5py (install-deps.sh), which another Python on PATH may lack.
find_program(IBDEM_H5PY_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(IBDEM_H5PY_PYTHON)
  execute_process(COMMAND ${IBDEM_H5PY_PYTHON} -c "import h5py" RESULT_VARIABLE _h5py_missing OUTPUT_QUIET ERROR_QUIET)
endif()
if(IBDEM_H5PY_PYTHON AND NOT _h5py_missing)
  add_test(NAME tools_checkpoint_h5py
           COMMAND ${IBDEM_H5PY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/checkpoint_h5py_test.py
                   $<TARGET_FILE:ibdem> ${PROJECT_SOURCE_DIR})
  set_tests_properties(tools_checkpoint_h5py PROPERTIES LABELS default TIMEOUT 300)
else()
  message(WARNING "python3-h5py not found for /usr/bin/python3: test tools_checkpoint_h5py left out "
                  "(scripts/install-deps.sh installs it)")
endif()
ibdem_test(regression_gas_only SOURCES regression/gas_only.cpp TIMEOUT 900)
add_dependencies(regression_gas_only ibdem)
ibdem_test(verification_cylinder_solvers SOURCES verification/cylinder_solvers.cpp LIBS ibdem_geometry TIMEOUT 900)
ibdem_test(verification_wall_faces SOURCES verification/wall_faces.cpp TIMEOUT 600)
add_dependencies(verification_wall_faces ibdem)
ibdem_test(validation_plates_bed SOURCES validation/plates_bed.cpp LABEL validation TIMEOUT 1800)
add_dependencies(validation_plates_bed ibdem)
ibdem_test(regression_run_safety SOURCES regression/run_safety.cpp TIMEOUT 600)
add_dependencies(regression_run_safety ibdem)
ibdem_test(unit_placed_shape SOURCES unit/placed_shape.cpp LIBS ibdem_geometry)

# MPI (issue 19): Catch2 programs run under mpirun on 1, 2 and 4 ranks
# (--oversubscribe: the 2-core CI machine; as root), as NAME_1, NAME_2, NAME_4.
function(ibdem_mpi_test name source)  # further arguments: libraries
  ibdem_test(${name} SOURCES ${source} NO_CTEST LIBS ${ARGN})
  foreach(np 1 2 4)
    add_test(NAME ${name}_${np}
             COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe ${MPIEXEC_NUMPROC_FLAG} ${np} $<TARGET_FILE:${name}>)
    set_tests_properties(${name}_${np} PROPERTIES LABELS "default;mpi" TIMEOUT 600
                         ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=1")
  endforeach()
endfunction()
# The DEM divided between ranks against one process; its checkpoint in pieces.
ibdem_mpi_test(mpi_dem_decomposition mpi/dem_decomposition.cpp ibdem_io)
# The gas-particle coupling with the particles divided, against one process.
ibdem_mpi_test(mpi_coupling_ranks mpi/coupling_ranks.cpp)
# The gas grid's slabs and their halo exchange, against the whole grid.
ibdem_mpi_test(mpi_gas_halo mpi/gas_halo.cpp)
# The gas solver stepping its slab of a divided grid, against the whole grid.
ibdem_mpi_test(mpi_gas_divided mpi/gas_divided.cpp)
# The gas's multigrid solve shared out between ranks, against one process.
ibdem_mpi_test(mpi_struct_system_ranks mpi/struct_system_ranks.cpp)
# `mpirun -np 2 / 4 ibdem run` against one rank (it calls mpirun itself).
ibdem_test(mpi_run_ranks SOURCES mpi/run_ranks.cpp TIMEOUT 900)
set_tests_properties(mpi_run_ranks PROPERTIES LABELS "default;mpi")
target_compile_definitions(mpi_run_ranks PRIVATE IBDEM_MPIEXEC="${MPIEXEC_EXECUTABLE}")
add_dependencies(mpi_run_ranks ibdem)
