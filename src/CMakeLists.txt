# The core library: one static library per module, each with an fmp::<module> alias.
# Dependencies point one way only; docs/DESIGN.md section 1 states the graph, and ctest's
# design_module_graph checks it against these targets.

function(fmp_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS" ${ARGN})
  add_library(fmp_${name} STATIC ${M_SOURCES})
  target_include_directories(fmp_${name} PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_BINARY_DIR})
  target_link_libraries(fmp_${name} PUBLIC ${M_DEPS})
  add_library(fmp::${name} ALIAS fmp_${name})
  set_property(GLOBAL APPEND PROPERTY FMP_MODULES ${name})
endfunction()

# common: the tool layer, the error type, SHA-256 (OpenSSL's libcrypto) and temporary files.
find_package(OpenSSL REQUIRED)
fmp_module(common SOURCES common/error.cc common/cli.cc common/sha256.cc common/temp_file.cc
          common/status_line.cc
  DEPS OpenSSL::Crypto)

# geometry: the only module that includes CGAL. Each .cc here that includes CGAL is one
# expensive translation unit; keep their number small.
fmp_module(geometry
  SOURCES geometry/types.cc geometry/exact.cc geometry/free_slice.cc geometry/convex_partition.cc
  DEPS fmp::common CGAL::CGAL)

fmp_module(io
  SOURCES io/artefact.cc io/task.cc io/task_ranges.cc io/contact_goal.cc io/task_report.cc io/kinds.cc io/placement_eval.cc io/summary.cc
          io/validate.cc io/validate_cspace.cc io/validate_graph.cc io/validate_plan.cc io/validate_commands.cc io/validate_trace.cc
  DEPS fmp::geometry fmp::proto)

fmp_module(cspace
  SOURCES cspace/model.cc cspace/cedge.cc cspace/events.cc cspace/sections.cc cspace/decompose.cc
          cspace/query.cc
  DEPS fmp::io Eigen3::Eigen)

fmp_module(graph
  SOURCES graph/arcs.cc graph/build.cc graph/index.cc
  DEPS fmp::cspace)

# uncertainty: the uncertainty model (DESIGN.md section 3): contact frames and friction cones,
# Contact Configuration Domains, Generalized Force Domains, the damper and the motion regions.
fmp_module(uncertainty
  SOURCES uncertainty/friction_cone.cc uncertainty/bounds.cc uncertainty/contact_domain.cc
          uncertainty/force_domain.cc uncertainty/damper.cc uncertainty/motion_region.cc
          uncertainty/load_bound.cc
  DEPS fmp::cspace)

fmp_module(planning
  SOURCES planning/synthesis.cc planning/plan_path.cc planning/evaluation.cc planning/references.cc
  DEPS fmp::graph fmp::uncertainty)

# motion: the motion commands of a plan and the thesis' Compute-motion and Terminate (4.4, 4.5.1;
# DESIGN.md section 5), used by cmd-gen and the executor (the robot server needs none of it).
fmp_module(motion
  SOURCES motion/motion.cc
  DEPS fmp::planning)

# render: SVG pictures (slices of a decomposition, plans, graphs). No CGAL here.
fmp_module(render
  SOURCES render/svg.cc render/slice.cc render/plan.cc render/graph_view.cc render/config.cc
          render/commands.cc render/execution.cc
  DEPS fmp::planning fmp::motion)

# sim: sampled worlds, the quasi-static contact physics, the force loop and the simulated robot
# behind sim/robot.h (DESIGN.md section 6). It sits above planning in the layering but links only
# io (and geometry): it checks the planner's evaluation, so it must not use src/uncertainty's or
# src/planning's damper code. Never depends on RPC.
fmp_module(sim
  SOURCES sim/random.cc sim/world.cc sim/contact.cc sim/lcp.cc sim/physics.cc sim/force_loop.cc
          sim/simulated_robot.cc sim/simulate_motion.cc
  DEPS fmp::io Eigen3::Eigen)

# simcheck: the check of the evaluation by simulation (motion-eval --simulate):
# the glue between the independent physics (sim) and the planner's verdicts (planning).
fmp_module(simcheck
  SOURCES simcheck/simcheck.cc simcheck/sweep.cc
  DEPS fmp::sim fmp::planning)

# execute: Task-execution (thesis 4.5.1; DESIGN.md section 6): the commands run in many sampled
# worlds through sim::TrialRobot, Estimate-parameters, the baselines, the statistics and the trace.
fmp_module(execute
  SOURCES execute/execute.cc execute/estimate.cc execute/limits.cc execute/report.cc execute/merge.cc
          execute/confirm.cc
  DEPS fmp::motion fmp::sim fmp::io)

# robot_rpc: the robot interface, Cap'n Proto messages over a socket (proto/robot.capnp, docs/ROBOT-RPC.md): the
# server robot-sim runs and the client adapter execute --robot drives. The only module (with
# tools/robot-sim) that links Cap'n Proto; sim never depends on it.
if(FMP_STATIC_DEPS)
  # CapnProtoTargets.cmake prefers libcapnp-<version>.so by its full name; point it at the archives.
  foreach(lib kj capnp)
    find_library(CapnProto_${lib}_IMPORTED_LOCATION NAMES lib${lib}.a)
  endforeach()
endif()
find_package(CapnProto REQUIRED)
set(CAPNPC_SRC_PREFIX ${CMAKE_SOURCE_DIR}/proto)
set(CAPNPC_OUTPUT_DIR ${CMAKE_BINARY_DIR}/capnp)
file(MAKE_DIRECTORY ${CAPNPC_OUTPUT_DIR})
capnp_generate_cpp(FMP_CAPNP_SRCS FMP_CAPNP_HDRS ${CMAKE_SOURCE_DIR}/proto/robot.capnp)
set_source_files_properties(${FMP_CAPNP_SRCS} PROPERTIES COMPILE_OPTIONS -w)
fmp_module(robot_rpc
  SOURCES robot_rpc/address.cc robot_rpc/message_socket.cc robot_rpc/convert.cc robot_rpc/server.cc robot_rpc/client.cc
          ${FMP_CAPNP_SRCS} ${FMP_CAPNP_HDRS}
  DEPS fmp::sim CapnProto::capnp)
target_include_directories(fmp_robot_rpc PUBLIC ${CAPNPC_OUTPUT_DIR})

# Everything, for the unit-test binary.
add_library(fmp_all_modules INTERFACE)
target_link_libraries(fmp_all_modules INTERFACE fmp::common fmp::geometry fmp::io fmp::cspace fmp::graph fmp::uncertainty fmp::planning fmp::motion fmp::render fmp::sim fmp::simcheck fmp::execute fmp::robot_rpc)
