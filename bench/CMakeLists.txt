# Benchmarks (configured with -DFMP_BUILD_BENCH=ON; `make bench` builds them into build-bench and
# runs bench/run.sh). See docs/BENCHMARKS.md for the results and how to read them.
#
# cspace_families.py (cspace-build on generated task families and the samples) needs only the
# built tools in ${CMAKE_BINARY_DIR}/bin, so there is nothing to compile for it here.
#
# The fmp-vs-OMPL comparison: bench/ompl/ (ompl-plan, make_scenes.py, compare.py).
add_subdirectory(sim)   # sim-bench, force-loop-report (no dependency beyond fmp::sim)
add_subdirectory(ompl)

# The cost of motion evaluation (Configuration- and Arc-Evaluation, thesis 4.3.1) on the samples:
# bench/run.sh's `evaluation` benchmark runs it.
add_executable(evaluation-bench evaluation_bench.cc)
target_link_libraries(evaluation-bench PRIVATE fmp::planning)
set_target_properties(evaluation-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# The control round trip over the robot protocol (docs/BENCHMARKS.md "Robot RPC"): runs
# robot-sim from the same bin directory.
add_executable(robot-rpc-bench robot_rpc_bench.cc)
target_link_libraries(robot-rpc-bench PRIVATE fmp::robot_rpc)
target_compile_definitions(robot-rpc-bench PRIVATE FMP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_target_properties(robot-rpc-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_dependencies(robot-rpc-bench robot-sim)

# What handing a control period to another process and back costs on the machine, with no fmp
# code in it (docs/BENCHMARKS.md "The floor of a round trip").
add_executable(handoff-floor handoff_floor.cc)
set_target_properties(handoff-floor PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
