# The core library: one static library per module, each with an fmp::<module> alias.
# Dependencies point one way only (see the top-level CMakeLists.txt).

function(fmp_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS" ${ARGN})
  add_library(fmp_${name} STATIC ${M_SOURCES})
  target_include_directories(fmp_${name} PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_BINARY_DIR})
  target_link_libraries(fmp_${name} PUBLIC ${M_DEPS})
  add_library(fmp::${name} ALIAS fmp_${name})
endfunction()

fmp_module(common SOURCES common/error.cc common/cli.cc common/sha256.cc common/temp_file.cc)

# geometry: the only module that includes CGAL. Each .cc here that includes CGAL is one
# expensive translation unit; keep their number small.
fmp_module(geometry
  SOURCES geometry/types.cc geometry/exact.cc geometry/free_slice.cc geometry/convex_partition.cc
  DEPS fmp::common CGAL::CGAL)

fmp_module(io
  SOURCES io/artefact.cc io/task.cc io/task_report.cc io/kinds.cc io/placement_eval.cc io/summary.cc
          io/validate.cc io/validate_cspace.cc io/validate_graph.cc io/validate_plan.cc
  DEPS fmp::geometry fmp::proto)

fmp_module(cspace
  SOURCES cspace/model.cc cspace/cedge.cc cspace/events.cc cspace/sections.cc cspace/decompose.cc
          cspace/query.cc
  DEPS fmp::io Eigen3::Eigen)

fmp_module(graph
  SOURCES graph/arcs.cc graph/build.cc graph/search.cc
  DEPS fmp::cspace)

# uncertainty: contact frames and friction cones (DESIGN.md section 3); the CCDs, GFDs and
# Arc-Evaluation come with the uncertainty issue.
fmp_module(uncertainty
  SOURCES uncertainty/friction_cone.cc
  DEPS fmp::cspace)

fmp_module(planning
  SOURCES planning/synthesis.cc planning/plan_path.cc
  DEPS fmp::graph fmp::uncertainty)

# render: SVG pictures (slices of a decomposition, plans, graphs). No CGAL here.
fmp_module(render
  SOURCES render/svg.cc render/slice.cc render/plan.cc render/graph_view.cc
  DEPS fmp::planning)

# sim: the robot interface (src/sim/robot.h) the executor will drive; header only for now.
add_library(fmp_sim INTERFACE)
target_include_directories(fmp_sim INTERFACE ${CMAKE_SOURCE_DIR}/src)
add_library(fmp::sim ALIAS fmp_sim)

# Everything, for the unit-test binary.
add_library(fmp_all_modules INTERFACE)
target_link_libraries(fmp_all_modules INTERFACE fmp::common fmp::geometry fmp::io fmp::cspace fmp::graph fmp::uncertainty fmp::planning fmp::render fmp::sim)
