include(GoogleTest)

# The tests' own code is compiled with less optimisation than the code under test (the
# libraries and the crisp binary keep the build's): at -O0 in sanitizer builds, in half the
# time, and at -O1 in optimised builds, where -O3 took a third longer and gained the tests
# nothing. OPTIMIZED tests (below) keep the build's level.
if(CRISP_SANITIZE)
  set(CRISP_TEST_OPTIMIZATION -O0)
  set(CRISP_TEST_OPTIMIZED_LEVEL -O1)
elseif(CMAKE_BUILD_TYPE MATCHES "^(Release|RelWithDebInfo|MinSizeRel)$")
  set(CRISP_TEST_OPTIMIZATION -O1)
  string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type)
  string(REGEX MATCH "-O[0-9s]" CRISP_TEST_OPTIMIZED_LEVEL "${CMAKE_CXX_FLAGS_${build_type}}")
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12 at -O1 warns falsely on std::string's operator+ chains (a 32-byte string
    # "written past its end", GCC bug 105651, and its -Wstringop-overflow and -overread
    # twins); the sanitizer builds check the tests' real bounds.
    list(APPEND CRISP_TEST_OPTIMIZATION -Wno-array-bounds -Wno-stringop-overflow
                                        -Wno-stringop-overread)
  endif()
endif()
add_compile_options(${CRISP_TEST_OPTIMIZATION})

# One precompiled header for every test executable: GoogleTest, Eigen, nlohmann/json and the
# model and controller headers took most of each test's compile time (5 of 7 s for a small
# test). Built by a program of its own, without the tests' per-directory definitions (a
# header built with CRISP_TEST_DIR=a is refused by clang where it is b).
add_executable(crisp_test_pch support/pch_donor.cpp)
target_link_libraries(crisp_test_pch PRIVATE GTest::gtest crisp::core crisp::sim
                                             nlohmann_json::nlohmann_json)
target_precompile_headers(crisp_test_pch PRIVATE
  <algorithm> <array> <atomic> <chrono> <cmath> <cstdint> <cstdio> <cstdlib> <filesystem>
  <fstream> <functional> <map> <memory> <random> <sstream> <string> <thread> <vector>
  <Eigen/Dense> <gtest/gtest.h> <nlohmann/json.hpp>
  <crisp/algorithms/algorithms.hpp> <crisp/algorithms/lie.hpp> <crisp/control/controller.hpp>
  <crisp/model/urdf_loader.hpp> <crisp/sim/mujoco_plant.hpp>)

# The helpers that tests of several folders share (support/): on every test's include path,
# and CRISP_TEST_SUPPORT_DIR names the folder for its scripts.
set(CRISP_TEST_SUPPORT_DIR ${CMAKE_CURRENT_SOURCE_DIR}/support)

# crisp_add_test(NAME SOURCES... [OPTIMIZED] [WHOLE_SUITES SUITE...]): a GoogleTest
# executable whose tests ctest runs one per process. A suite named in WHOLE_SUITES is one
# ctest test instead: its fixture's SetUpTestSuite (a simulated log, a benchmark run) is
# expensive and would be redone by every process. OPTIMIZED keeps the build's optimisation
# (where tests are otherwise compiled at -O0 or -O1), for tests whose own code does the heavy
# work; those compile without the shared header, which is built at the tests' level (GCC 12
# crashes on a header built at -O1 used at -O3; clang refuses one from -O0 at -O1).
# The tests that render offscreen with Mesa (the simulated cameras) run without LeakSanitizer
# under AddressSanitizer: Mesa's driver leaks at eglTerminate and is unloaded there, so its
# frames are "<unknown module>" and no suppression can name them (tests/sanitizers.md).
set(CRISP_RENDERING_TEST_ENVIRONMENT)
if(CRISP_SANITIZE MATCHES "address")
  set(CRISP_RENDERING_TEST_ENVIRONMENT ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
endif()

function(crisp_add_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "OPTIMIZED" "" "WHOLE_SUITES;ENVIRONMENT")
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE GTest::gtest_main crisp::core crisp::sim)
  if(arg_OPTIMIZED AND CRISP_TEST_OPTIMIZATION)
    target_compile_options(${name} PRIVATE ${CRISP_TEST_OPTIMIZED_LEVEL})
  else()
    target_precompile_headers(${name} REUSE_FROM crisp_test_pch)
  endif()
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/tests
                                             ${CRISP_TEST_SUPPORT_DIR})
  target_compile_definitions(${name} PRIVATE CRISP_DATA_DIR="${CRISP_SOURCE_DATA_DIR}"
                                             CRISP_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
                                             CRISP_TEST_SUPPORT_DIR="${CRISP_TEST_SUPPORT_DIR}")
  set(filter "*")
  if(arg_WHOLE_SUITES)
    list(JOIN arg_WHOLE_SUITES ".*:" whole)
    set(filter "-${whole}.*")
  endif()
  set(environment)
  if(arg_ENVIRONMENT)
    set(environment ENVIRONMENT "${arg_ENVIRONMENT}")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "${filter}" PROPERTIES LABELS unit
                       ${environment})
  foreach(suite ${arg_WHOLE_SUITES})
    add_test(NAME ${suite} COMMAND ${name} --gtest_filter=${suite}.*)
    # Long: started first, so a parallel ctest does not end on it alone.
    set_tests_properties(${suite} PROPERTIES LABELS unit COST 100 ${environment})
  endforeach()
endfunction()

# The heap-allocation counter of the no-allocation tests: replaces malloc, or in sanitizer
# builds (whose allocators cannot be replaced) uses their allocation hooks.
add_library(crisp_allocation_counter OBJECT support/allocation_counter.cpp)
target_include_directories(crisp_allocation_counter PUBLIC ${CRISP_TEST_SUPPORT_DIR}
                                                   PRIVATE ${CMAKE_SOURCE_DIR}/libcrisp/include)
if(CRISP_SANITIZE)
  target_compile_definitions(crisp_allocation_counter PRIVATE CRISP_SANITIZER_ALLOCATOR=1)
endif()

# The dependency rule of the architecture, on the sources (fails naming the include).
add_test(NAME layering COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_layering.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(layering PROPERTIES LABELS unit)

# One folder per source folder it tests (firmware_loop/ one per part, as its sources), cli/
# for every test of the crisp command (through the binary or a subcommand in process), and
# fuzz/, python/ and install/ across the tree; support/ holds the shared helpers.
add_subdirectory(libcrisp)
add_subdirectory(sim)
add_subdirectory(firmware_loop)
add_subdirectory(identify)
add_subdirectory(session)
add_subdirectory(cli)
add_subdirectory(fuzz)
# The python3 that tests run (CRISP_TEST_PYTHON, with CRISP_SANITIZER_PRELOAD_ENV): the
# system's; under ThreadSanitizer, which needs a position-independent program (Debian's
# python3 is not one), its interpreter embedded in crisp_test_python.
find_program(CRISP_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
set(CRISP_TEST_PYTHON "${CRISP_SYSTEM_PYTHON}")
if(TARGET crisp_python)
  set(CRISP_TEST_PYTHON "${CRISP_PYTHON_EXECUTABLE}")
  if(CRISP_SANITIZE MATCHES "thread")
    find_package(Python3 COMPONENTS Development.Embed REQUIRED)
    add_executable(crisp_test_python python/python_main.cpp)
    target_link_libraries(crisp_test_python PRIVATE Python3::Python)
    set(CRISP_TEST_PYTHON "$<TARGET_FILE:crisp_test_python>")
  endif()
  add_subdirectory(python)
endif()
add_subdirectory(install)
