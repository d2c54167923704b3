# Unit tests (GoogleTest, beside the code as src/<module>/*_test.cc) and golden tests (lit +
# FileCheck under tests/lit), all run by ctest.

file(GLOB_RECURSE FMP_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*_test.cc)
if(FMP_UNIT_TESTS)
  add_executable(fmp_unit_tests ${FMP_UNIT_TESTS})
  target_link_libraries(fmp_unit_tests PRIVATE fmp_all_modules GTest::gtest_main)
  target_compile_definitions(fmp_unit_tests PRIVATE FMP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(fmp_unit_tests DISCOVERY_TIMEOUT 60)
endif()

# lit: Debian's llvm-14-tools ships lit.py and FileCheck.
find_program(FMP_FILECHECK NAMES FileCheck-14 FileCheck PATHS /usr/lib/llvm-14/bin REQUIRED)
find_file(FMP_LIT lit.py PATHS /usr/lib/llvm-14/build/utils/lit NO_DEFAULT_PATH REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
# The directory of the real FileCheck (/usr/bin has only FileCheck-14), where not and count are too.
get_filename_component(FMP_FILECHECK_REAL ${FMP_FILECHECK} REALPATH)
get_filename_component(FMP_FILECHECK_DIR ${FMP_FILECHECK_REAL} DIRECTORY)
configure_file(lit/lit.site.cfg.py.in ${CMAKE_CURRENT_BINARY_DIR}/lit/lit.site.cfg.py @ONLY)
add_test(NAME lit
  COMMAND ${Python3_EXECUTABLE} ${FMP_LIT} -sv ${CMAKE_CURRENT_BINARY_DIR}/lit)

# The module graph of docs/DESIGN.md against the targets' link libraries (written here, at
# configure time, from src/CMakeLists.txt's fmp_module targets) and the includes of src/.
get_property(FMP_MODULES GLOBAL PROPERTY FMP_MODULES)
set(FMP_MODULE_GRAPH "")
foreach(m ${FMP_MODULES})
  get_target_property(libs fmp_${m} LINK_LIBRARIES)
  if(NOT libs)
    set(libs "")
  endif()
  string(REPLACE ";" " " libs "${libs}")
  string(APPEND FMP_MODULE_GRAPH "${m}: ${libs}\n")
endforeach()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/module-graph.txt "${FMP_MODULE_GRAPH}")
add_test(NAME design_module_graph
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/design/check_module_graph.py
          --design ${CMAKE_SOURCE_DIR}/docs/DESIGN.md --cmake-graph ${CMAKE_CURRENT_BINARY_DIR}/module-graph.txt
          --src ${CMAKE_SOURCE_DIR}/src)

# The house style (.clang-format: Google, 120 columns) and the function length, over every tracked
# C++ file: `make format` rewrites the files, scripts/format-check.sh lists those it would change;
# scripts/long-functions.py lists the functions in src/ over 80 lines.
add_test(NAME format_check COMMAND ${CMAKE_SOURCE_DIR}/scripts/format-check.sh)
add_test(NAME long_functions COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/long-functions.py --fail)

# C-space soundness and coverage (tests/cspace/check_cspace.py): the decomposition of cspace-build
# checked against placement-check, the exact oracle that shares no code with src/cspace/. Seeds,
# sample counts and jobs are explicit. Added only once the cspace-build target exists.
if(TARGET cspace-build AND TARGET cspace-query)
  set(FMP_CSPACE_CHECK ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cspace/check_cspace.py
      --bin ${CMAKE_BINARY_DIR}/bin)
  file(GLOB FMP_SAMPLE_TASKS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/samples/*/task.txtpb)
  add_test(NAME cspace_soundness_samples
    COMMAND ${FMP_CSPACE_CHECK} --per-cell 20 --coverage 10000 --seed 20240601 --jobs 2
            --work ${CMAKE_CURRENT_BINARY_DIR}/cspace/samples ${FMP_SAMPLE_TASKS})
  # 50 random tasks, generated at test time into the build tree (a fixture).
  set(FMP_RANDOM_TASKS_DIR ${CMAKE_CURRENT_BINARY_DIR}/cspace/random-tasks)
  set(FMP_RANDOM_TASKS "")
  foreach(i RANGE 0 49)
    string(LENGTH "${i}" len)
    if(len EQUAL 1)
      set(i "00${i}")
    else()
      set(i "0${i}")
    endif()
    list(APPEND FMP_RANDOM_TASKS ${FMP_RANDOM_TASKS_DIR}/task-${i}.txtpb)
  endforeach()
  add_test(NAME cspace_random_tasks_generate
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cspace/gen_tasks.py
            --count 50 --seed 7301 --out ${FMP_RANDOM_TASKS_DIR} --bin ${CMAKE_BINARY_DIR}/bin
            --quiet)
  set_tests_properties(cspace_random_tasks_generate PROPERTIES
    FIXTURES_SETUP fmp_random_tasks TIMEOUT 120)
  add_test(NAME cspace_soundness_random
    COMMAND ${FMP_CSPACE_CHECK} --per-cell 10 --coverage 2000 --seed 7302 --jobs 2
            --work ${CMAKE_CURRENT_BINARY_DIR}/cspace/random ${FMP_RANDOM_TASKS})
  set_tests_properties(cspace_soundness_samples cspace_soundness_random PROPERTIES
    PROCESSORS 2 TIMEOUT 300)
  set_tests_properties(cspace_soundness_random PROPERTIES FIXTURES_REQUIRED fmp_random_tasks)
  # Invariance (tests/cspace/check_invariance.py): every sample, degenerate task and random
  # task moved by (-3, +3) m, (+30, -30) m and (-30, +30) m (task-check's range is +-1e5 mm),
  # rotated by 90 degrees, by 37.3 degrees with its workspace frame (task.proto
  # Workspace.frame_deg), and scaled by 2^-7, 2^7, 100 and 0.01: the same slabs, prisms, items and
  # critical orientations (to 1e-9 rad); the samples, degenerate tasks, the posts and task-check's
  # minimal task (its range ends at +-90 deg are parallel orientations), transformed, also through
  # check_cspace.py, and also turned by 30 degrees and back (rotback:30: the rounding of turned
  # coordinates). 0.01 is not dyadic and rounding splits multiple roots at parallel orientations
  # into real roots up to ~1e-7 rad apart (l-peg x0.01, the minimal task turned): one root cluster,
  # certified (cspace/tolerances.h kRootClusterRad). The random tasks scaled by 0.01 lose the exact
  # collinearity of three consecutive vertices in 20 of the 50: such a vertex is collinear to
  # kCollinearRelative. About 45 s with 2 jobs; the long setting: --soundness on every task.
  file(GLOB FMP_DEGENERATE_TASKS_CS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cspace/degenerate/*.txtpb)
  set(FMP_INVARIANCE ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cspace/check_invariance.py
      --bin ${CMAKE_BINARY_DIR}/bin --jobs 2 --quiet --seed 7)
  set(FMP_INVARIANCE_TRANSFORMS move:-3000:3000,move:30000:-30000,move:-30000:30000,rot90:1,rot:37.3,scale:0.0078125,scale:128,scale:100,scale:0.01)
  add_test(NAME cspace_invariance_random COMMAND ${FMP_INVARIANCE} --transforms ${FMP_INVARIANCE_TRANSFORMS} ${FMP_RANDOM_TASKS})
  # The posts case too (its double roots at 45 deg are one orientation, by RefineDoubleRoot, at
  # every position and scale).
  add_test(NAME cspace_invariance_samples
    COMMAND ${FMP_INVARIANCE} --transforms ${FMP_INVARIANCE_TRANSFORMS},rotback:30 --soundness --per-cell 2 --coverage 300
            ${FMP_SAMPLE_TASKS} ${FMP_DEGENERATE_TASKS_CS} ${CMAKE_CURRENT_SOURCE_DIR}/cspace/posts/posts-0.txtpb
            ${CMAKE_CURRENT_SOURCE_DIR}/lit/Inputs/task-check/valid-minimal.txtpb)
  set_tests_properties(cspace_invariance_random cspace_invariance_samples
    PROPERTIES PROCESSORS 2 TIMEOUT 300)
  set_tests_properties(cspace_invariance_random PROPERTIES FIXTURES_REQUIRED fmp_random_tasks)
  # The posts case at the origin, at (9900, 9900) and at (30000, 30000) mm: sound and covered.
  add_test(NAME cspace_soundness_posts
    COMMAND ${FMP_CSPACE_CHECK} --per-cell 20 --coverage 5000 --seed 7 --jobs 2
            --work ${CMAKE_CURRENT_BINARY_DIR}/cspace/posts
            ${CMAKE_CURRENT_SOURCE_DIR}/cspace/posts/posts-0.txtpb ${CMAKE_CURRENT_SOURCE_DIR}/cspace/posts/posts-9900.txtpb
            ${CMAKE_CURRENT_SOURCE_DIR}/cspace/posts/posts-30000.txtpb)
  set_tests_properties(cspace_soundness_posts PROPERTIES PROCESSORS 2 TIMEOUT 120)
endif()

# Plans end to end (tests/planning/check_plans.py): every sample's plan, at the sample's uncertainty
# and a tenth of it, sampled every 0.01 mm in q and checked by placement-check (free arcs free,
# contact arcs touching), its labels checked against motion-eval, determinism of plan-synth,
# NON-FEASIBLE for an unreachable goal.
if(TARGET plan-synth)
  file(GLOB FMP_DEGENERATE_TASKS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cspace/degenerate/*.txtpb)
  add_test(NAME plans_collision_free
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/planning/check_plans.py
            --bin ${CMAKE_BINARY_DIR}/bin --step 0.01 --uncertainty-scale 1 --uncertainty-scale 0.1
            --infeasible ${CMAKE_CURRENT_SOURCE_DIR}/planning/unreachable.txtpb
            ${FMP_SAMPLE_TASKS} ${FMP_DEGENERATE_TASKS})
  set_tests_properties(plans_collision_free PROPERTIES TIMEOUT 300)
  # Property test: 200 seeded random tasks, initial and goal on critical orientations,
  # on C-obstacle edge lines and at random; every plan free every 0.01 mm by placement-check,
  # every NON-FEASIBLE confirmed by an independent grid search of the free space, no non-finite
  # number in any artefact; --corner-lines also draws them between two corners at one height (a
  # zero-clearance gap). About 32 s with 2 jobs; a longer setting: --count 1000 --grid 0.5.
  add_test(NAME plans_property_random
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/planning/check_connectivity.py
            --bin ${CMAKE_BINARY_DIR}/bin --count 200 --seed 15 --jobs 2 --grid 1 --split-depth 4 --corner-lines)
  set_tests_properties(plans_property_random PROPERTIES PROCESSORS 2 TIMEOUT 300)
  # The degenerate inputs through the soundness/coverage checker too.
  add_test(NAME cspace_soundness_degenerate
    COMMAND ${FMP_CSPACE_CHECK} --per-cell 20 --coverage 5000 --seed 424242 --jobs 2
            --work ${CMAKE_CURRENT_BINARY_DIR}/cspace/degenerate ${FMP_DEGENERATE_TASKS})
  set_tests_properties(cspace_soundness_degenerate PROPERTIES PROCESSORS 2 TIMEOUT 300)
endif()

# Every artefact reader under seeded damaged artefacts and resealed hand edits, and the pipeline
# under extreme task values (tests/fuzz/fuzz.py, docs/ROBUSTNESS.md): no signal, no sanitizer
# report, no internal error, a documented exit code, nothing on stdout and no output file on error,
# no damaged payload accepted, task-check's verdict that of the stated ranges. A few hundred of each
# here (about a minute on 2 cores); `make fuzz` runs thousands.
if(TARGET plan-synth AND TARGET render AND TARGET fmp-pb)
  add_test(NAME fuzz_readers
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz.py --bin ${CMAKE_BINARY_DIR}/bin
            --cases 300 --edits 500 --tasks 24 --seed 14 --jobs 2 --work ${CMAKE_CURRENT_BINARY_DIR}/fuzz)
  set_tests_properties(fuzz_readers PROPERTIES PROCESSORS 2 TIMEOUT 300)
endif()

# The guarantee test (tests/guarantee/check_guarantees.py, docs/EXECUTION.md "The guarantee test"):
# 10 generated assembly-like tasks (seed 1), planned at x1 and x0.1; every FREE or GUARANTEED plan
# run in 200 worlds of each kind its declaration allows (execute, and --shape-errors), the position
# baseline in the same worlds; a failing trial fails the test unless known_failures.txt records it.
# About a minute with 2 jobs; `make guarantees` runs 50 tasks in 1,000 worlds.
if(TARGET execute AND TARGET plan-synth AND TARGET cmd-gen AND TARGET fmp-pb)
  add_test(NAME guarantees_generated
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/guarantee/check_guarantees.py
            --bin ${CMAKE_BINARY_DIR}/bin --work ${CMAKE_CURRENT_BINARY_DIR}/guarantee --generate 10 --gen-seed 1
            --scales 1,0.1 --worlds 200 --seed 1 --jobs 2)
  set_tests_properties(guarantees_generated PROPERTIES PROCESSORS 2 TIMEOUT 300)
endif()
