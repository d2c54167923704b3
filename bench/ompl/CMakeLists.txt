# The fmp-vs-OMPL benchmark (DESIGN.md section 7): ompl-plan plans a task with an OMPL sampling
# planner on fmp's exact collision check (fmp::io); compare.py runs it against the fmp pipeline on
# the scenes of make_scenes.py. Built only with -DFMP_BUILD_BENCH=ON (needs libompl-dev).
find_package(ompl REQUIRED)
# Debian's omplConfig.cmake lists the development symlinks of the Boost libraries libompl.so was
# built against (libboost_filesystem.so, ...), which libompl-dev does not pull in. ompl-plan uses
# no Boost library itself and libompl.so names its own (runtime) ones, so drop the absent paths.
set(FMP_OMPL_LIBRARIES "")
foreach(lib ${OMPL_LIBRARIES})
  if(NOT IS_ABSOLUTE "${lib}" OR EXISTS "${lib}")
    list(APPEND FMP_OMPL_LIBRARIES "${lib}")
  endif()
endforeach()
add_executable(ompl-plan ompl_plan.cc)
target_include_directories(ompl-plan SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(ompl-plan PRIVATE fmp::io ${FMP_OMPL_LIBRARIES})
set_target_properties(ompl-plan PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
