# Tests in tiers (docs/style.md): unit (tiny), verification (analytic and
# literature numbers, data under verification/data with their sources).
# Slow ones carry the ctest label "validation" and stay out of .ci/run's
# default selection.
add_library(ibdem_test_main STATIC test_main.cpp)
target_link_libraries(ibdem_test_main PUBLIC Catch2::Catch2)

function(ibdem_test name)
  cmake_parse_arguments(T "" "LABEL;TIMEOUT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ibdem_core ibdem_test_main ${T_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
      IBDEM_BINARY="$<TARGET_FILE:ibdem>"
      IBDEM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}"
      IBDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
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
ibdem_test(unit_neighbor_list SOURCES unit/neighbor_list.cpp)
ibdem_test(unit_scene_errors SOURCES unit/scene_errors.cpp)
add_dependencies(unit_scene_errors ibdem)
ibdem_test(verification_chung_ooi SOURCES verification/chung_ooi.cpp)
ibdem_test(verification_rolling SOURCES verification/rolling.cpp)
ibdem_test(verification_energy SOURCES verification/energy_conservation.cpp TIMEOUT 600)
ibdem_test(verification_threads SOURCES verification/thread_consistency.cpp)
ibdem_test(unit_run_outputs SOURCES unit/run_outputs.cpp)
add_dependencies(unit_run_outputs ibdem)
ibdem_test(unit_vtk_output SOURCES unit/vtk_output.cpp LIBS ibdem_io)
vtk_module_autoinit(TARGETS unit_vtk_output MODULES VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
ibdem_test(verification_gas_channel SOURCES verification/gas_channel_flows.cpp TIMEOUT 600)
ibdem_test(unit_gas_boundaries SOURCES unit/gas_boundaries.cpp)
ibdem_test(verification_gas_particle_exchange SOURCES verification/gas_particle_exchange.cpp TIMEOUT 600)
ibdem_test(verification_settling_sphere SOURCES verification/settling_sphere.cpp LIBS ibdem_app TIMEOUT 900)
ibdem_test(verification_packed_bed SOURCES verification/packed_bed.cpp LIBS ibdem_app TIMEOUT 900)
ibdem_test(validation_fluidization SOURCES validation/fluidization.cpp LABEL validation TIMEOUT 7200 LIBS ibdem_io)
add_dependencies(validation_fluidization ibdem)
vtk_module_autoinit(TARGETS validation_fluidization MODULES VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
ibdem_test(unit_solid_fraction SOURCES unit/solid_fraction.cpp LIBS ibdem_geometry)
ibdem_test(verification_ibm_momentum SOURCES verification/ibm_momentum.cpp LIBS ibdem_geometry)
