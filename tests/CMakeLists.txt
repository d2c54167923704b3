# Unit tests (GoogleTest, beside the code as src/<module>/*_test.cc) and golden tests (lit +
# FileCheck under tests/lit), all run by ctest.

file(GLOB_RECURSE FMP_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*_test.cc)
if(FMP_UNIT_TESTS)
  add_executable(fmp_unit_tests ${FMP_UNIT_TESTS})
  target_link_libraries(fmp_unit_tests PRIVATE fmp_all_modules GTest::gtest_main)
  gtest_discover_tests(fmp_unit_tests DISCOVERY_TIMEOUT 60)
endif()

# lit: Debian's llvm-14-tools ships lit.py and FileCheck.
find_program(FMP_FILECHECK NAMES FileCheck-14 FileCheck PATHS /usr/lib/llvm-14/bin REQUIRED)
find_file(FMP_LIT lit.py PATHS /usr/lib/llvm-14/build/utils/lit NO_DEFAULT_PATH REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
get_filename_component(FMP_FILECHECK_DIR ${FMP_FILECHECK} DIRECTORY)
configure_file(lit/lit.site.cfg.py.in ${CMAKE_CURRENT_BINARY_DIR}/lit/lit.site.cfg.py @ONLY)
add_test(NAME lit
  COMMAND ${Python3_EXECUTABLE} ${FMP_LIT} -sv ${CMAKE_CURRENT_BINARY_DIR}/lit)
