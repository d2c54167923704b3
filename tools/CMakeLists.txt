# Thin mains over the library: each tools/<name>.cc parses its options with common/cli.h and
# calls one library function. One entry per tool: "<tool>=<library>[,<library>...]".
# fmp_tool_options parses the option values several tools share (tools/command_line.h).
add_library(fmp_tool_options STATIC command_line.cc)
target_link_libraries(fmp_tool_options PUBLIC fmp::planning)
set(FMP_TOOLS
  "task-check=fmp::io"
  "fmp-pb=fmp::io"
  "cspace-build=fmp::cspace"
  "cspace-query=fmp::planning"
  "graph-build=fmp::graph"
  "plan-synth=fmp::planning,fmp::execute,fmp_tool_options"
  "placement-check=fmp::io"
  "render=fmp::render,fmp_tool_options"
  "motion-eval=fmp::simcheck,fmp_tool_options"
  "cmd-gen=fmp::motion"
  "robot-sim=fmp::robot_rpc"
  "execute=fmp::execute,fmp::robot_rpc"
)
foreach(entry ${FMP_TOOLS})
  string(REPLACE "=" ";" parts "${entry}")
  list(GET parts 0 tool)
  list(GET parts 1 libs)
  string(REPLACE "," ";" libs "${libs}")
  add_executable(${tool} ${tool}.cc)
  target_link_libraries(${tool} PRIVATE ${libs})
  set_target_properties(${tool} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  if(FMP_STATIC_DEPS)
    target_link_options(${tool} PRIVATE -static-libstdc++ -static-libgcc)
  endif()
endforeach()
# cspace-build's exact free slices (CGAL's Boolean set operations and lazy exact numbers) allocate
# and free millions of small records; with mimalloc in place of glibc's malloc the build takes
# about a fifth less CPU, with the same decomposition (docs/BENCHMARKS.md, "cspace-build on task
# families"). Linked by name, so that it replaces malloc for the whole process; cspace-build.cc
# puts its heap on huge pages (FMP_MIMALLOC; "Page faults" there).
if(FMP_MIMALLOC)
  target_link_libraries(cspace-build PRIVATE mimalloc)
  target_compile_definitions(cspace-build PRIVATE FMP_MIMALLOC)
endif()
