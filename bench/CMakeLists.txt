# Benchmarks: runners that print figures (docs/benchmarks.md), never tests.
add_executable(ibdem_gas_bench gas_grid_bench.cpp)
target_link_libraries(ibdem_gas_bench PRIVATE ibdem_core)
add_executable(ibdem_geometry_bench geometry_bench.cpp)
target_link_libraries(ibdem_geometry_bench PRIVATE ibdem_app ibdem_geometry ibdem_core)
target_compile_definitions(ibdem_geometry_bench PRIVATE IBDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           IBDEM_BINARY="$<TARGET_FILE:ibdem>")
add_dependencies(ibdem_geometry_bench ibdem)
