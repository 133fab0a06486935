# Benchmarks: runners that print figures (docs/benchmarks.md), never tests.
add_executable(ibdem_gas_bench gas_grid_bench.cpp)
target_link_libraries(ibdem_gas_bench PRIVATE ibdem_core)
