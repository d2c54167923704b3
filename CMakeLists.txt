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

# The tools are small processes that the pipelines and the tests start thousands of times. Linked
# against the shared libraries, each start spent about 7.5 ms of CPU in the dynamic loader
# (relocating libstdc++, libprotobuf, libcrypto, GMP and MPFR), as much as the work of a small task;
# linked with the archives Debian ships beside them (the same -dev packages), 3.3 ms
# (docs/BENCHMARKS.md, "Start-up of the tools"). libc, libm and mimalloc (no archive in Debian) stay shared.
# Off under the sanitizers, whose runtime must interpose operator new.
option(FMP_STATIC_DEPS "Link the tools with the static archives of their C++ dependencies" ON)
if(FMP_STATIC_DEPS)
  set(Protobuf_USE_STATIC_LIBS ON)
  set(OPENSSL_USE_STATIC_LIBS ON)
  find_package(ZLIB REQUIRED)
  find_package(Threads REQUIRED)
endif()

find_package(Protobuf 3.21 REQUIRED)
if(FMP_STATIC_DEPS)
  # libprotobuf.a needs what libprotobuf.so brings along.
  set_property(TARGET protobuf::libprotobuf APPEND PROPERTY INTERFACE_LINK_LIBRARIES
    ZLIB::ZLIB Threads::Threads)
  # CGAL's FindGMP and FindMPFR search by plain names: let them find the archives.
  set(FMP_SAVED_SUFFIXES ${CMAKE_FIND_LIBRARY_SUFFIXES})
  set(CMAKE_FIND_LIBRARY_SUFFIXES .a)
endif()
find_package(CGAL REQUIRED)
if(FMP_STATIC_DEPS)
  set(CMAKE_FIND_LIBRARY_SUFFIXES ${FMP_SAVED_SUFFIXES})
endif()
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
