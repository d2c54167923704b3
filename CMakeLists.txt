# fmp: fine-motion planning for planar assembly under uncertainty.
# The modules of src/ and their one-way dependencies: docs/DESIGN.md section 1 (checked by ctest's
# design_module_graph against the targets of src/CMakeLists.txt).
cmake_minimum_required(VERSION 3.18)
# C is enabled because Debian's CapnProtoConfig.cmake probes libatomic with check_library_exists.
project(fmp VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

option(FMP_BUILD_TESTS "Build the unit and lit tests" ON)
option(FMP_BUILD_BENCH "Build the benchmarks (needs libbenchmark-dev, libompl-dev)" OFF)

find_package(Protobuf 3.21 REQUIRED)
find_package(CGAL REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
# mimalloc (libmimalloc-dev) replaces malloc in cspace-build (tools/CMakeLists.txt); off under the
# sanitizers (`make sanitize`), whose own allocator must see every allocation.
option(FMP_MIMALLOC "Link cspace-build with mimalloc" ON)
if(FMP_MIMALLOC)
  find_package(mimalloc 2.0 REQUIRED)
endif()

add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# Generated protobuf code: one library for every schema in proto/.
file(GLOB FMP_PROTOS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/proto/*.proto)
protobuf_generate_cpp(FMP_PROTO_SRCS FMP_PROTO_HDRS ${FMP_PROTOS})
add_library(fmp_proto STATIC ${FMP_PROTO_SRCS} ${FMP_PROTO_HDRS})
target_include_directories(fmp_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(fmp_proto PUBLIC protobuf::libprotobuf)
target_compile_options(fmp_proto PRIVATE -w)
add_library(fmp::proto ALIAS fmp_proto)

configure_file(src/common/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/fmp_version.h @ONLY)

enable_testing()
if(FMP_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

add_subdirectory(src)
add_subdirectory(tools)
if(FMP_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(FMP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
