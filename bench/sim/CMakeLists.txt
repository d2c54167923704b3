# The simulator's benchmark and the force loop's report (docs/BENCHMARKS.md "sim",
# docs/FORCE-LOOP.md). Plain executables on std::chrono: no dependency beyond fmp::sim.
foreach(prog sim-bench force-loop-report)
  string(REPLACE "-" "_" src ${prog})
  add_executable(${prog} ${src}.cc)
  target_link_libraries(${prog} PRIVATE fmp::sim fmp::render)
  target_compile_definitions(${prog} PRIVATE FMP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  set_target_properties(${prog} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endforeach()
