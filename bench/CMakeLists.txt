find_package(benchmark REQUIRED)
add_executable(ltsg_benchmarks governor_benchmark.cpp sim_benchmark.cpp learn_benchmark.cpp
                               record_benchmark.cpp mpc_benchmark.cpp)
target_link_libraries(ltsg_benchmarks PRIVATE ltsg::ltsg ltsg::learn_torch fmt::fmt
                                              benchmark::benchmark_main)
target_compile_definitions(ltsg_benchmarks PRIVATE LTSG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ltsg_set_warnings(ltsg_benchmarks)

# The update budget table (docs/performance.md): whole 100-run campaigns, not a microbenchmark.
add_executable(ltsg_update_budget update_budget.cpp)
target_link_libraries(ltsg_update_budget PRIVATE ltsg::ltsg fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(ltsg_update_budget PRIVATE LTSG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ltsg_set_warnings(ltsg_update_budget)

# What single-precision or coarser governor tables do to the verdicts (docs/flight.md, "Memory").
add_executable(ltsg_table_effect table_effect.cpp)
target_link_libraries(ltsg_table_effect PRIVATE ltsg::ltsg fmt::fmt)
ltsg_set_warnings(ltsg_table_effect)

# The network's share of the lanes' figures (docs/learning.md, "Candidates in lanes").
add_executable(ltsg_lanes_ablation lanes_ablation.cpp)
target_link_libraries(ltsg_lanes_ablation PRIVATE ltsg::ltsg fmt::fmt)
ltsg_set_warnings(ltsg_lanes_ablation)
