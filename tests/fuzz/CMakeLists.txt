# Fuzz targets for every parser and decoder (one fuzz_<name>.cpp each, seed corpus in
# corpus/<name>/ and the folders corpus/<name>.folders names, crashers kept in
# regressions/<name>/, dictionaries in dict/).
#
# Every build: fuzz_<name>_replay, the target with a small driver (replay_main.cpp) that runs
# it once on every file of its seeds and regressions: ctest fuzz_replay_<name>, label unit.
# With CRISP_FUZZ=ON (clang only): also fuzz_<name>, the libFuzzer executable
# (-fsanitize=fuzzer), and the libraries the targets reach are instrumented for coverage
# (-fsanitize=fuzzer-no-link); scripts/fuzz configures such a build and runs them.
option(CRISP_FUZZ "Build the libFuzzer targets of tests/fuzz (needs clang)" OFF)

if(CRISP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CRISP_FUZZ=ON needs clang (libFuzzer), e.g. "
                        "-DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14; "
                        "this build uses ${CMAKE_CXX_COMPILER_ID}")
  endif()
  # The coverage hooks of the instrumented libraries come with the sanitizer runtimes, which
  # every test executable linking those libraries then needs.
  if(NOT CRISP_SANITIZE)
    message(FATAL_ERROR "CRISP_FUZZ=ON needs a sanitizer build, e.g. -DCRISP_SANITIZE=address,undefined")
  endif()
  # Coverage feedback from the code under test (the executables get -fsanitize=fuzzer): the
  # libraries the targets link, and no other (the whole test suite runs on this tree in CI,
  # and the hooks cost time: identification's fits ran 4x slower with them than under TSan;
  # log_csv compiles identify's log reader itself).
  foreach(library crisp_core crisp_control crisp_presets crisp_loop crisp_can crisp_dds)
    if(TARGET ${library})
      target_compile_options(${library} PRIVATE -fsanitize=fuzzer-no-link)
    endif()
  endforeach()
endif()

set(CRISP_FUZZ_TARGETS urdf preset log_csv target_csv target_jsonl can_reply)
set(CRISP_FUZZ_LIBRARIES_urdf crisp::core)
set(CRISP_FUZZ_LIBRARIES_preset crisp::presets)
# The log reader alone (identify's other files need Ceres, which the reader does not use).
set(CRISP_FUZZ_SOURCES_log_csv ${CMAKE_SOURCE_DIR}/identify/src/joint_log.cpp)
set(CRISP_FUZZ_INCLUDES_log_csv ${CMAKE_SOURCE_DIR}/identify/include)
set(CRISP_FUZZ_LIBRARIES_log_csv crisp::core fmt::fmt)
set(CRISP_FUZZ_LIBRARIES_target_csv crisp::loop)
# The robot preset's gripper block read by the session's reader alone (the rest of the
# session, MuJoCo and the recorders, is not what these targets are about): fr3_gripper.hpp.
set(CRISP_FUZZ_GRIPPER_SOURCES ${CMAKE_SOURCE_DIR}/session/src/gripper_description.cpp)
set(CRISP_FUZZ_GRIPPER_INCLUDES ${CMAKE_SOURCE_DIR}/session/include ${CMAKE_SOURCE_DIR}/session/src)
set(CRISP_FUZZ_SOURCES_target_jsonl ${CRISP_FUZZ_GRIPPER_SOURCES})
set(CRISP_FUZZ_INCLUDES_target_jsonl ${CRISP_FUZZ_GRIPPER_INCLUDES})
set(CRISP_FUZZ_LIBRARIES_target_jsonl crisp::loop crisp::presets yaml-cpp fmt::fmt)
set(CRISP_FUZZ_LIBRARIES_can_reply crisp::can)
if(TARGET crisp_dds)
  list(APPEND CRISP_FUZZ_TARGETS dds_target)
  set(CRISP_FUZZ_SOURCES_dds_target ${CRISP_FUZZ_GRIPPER_SOURCES})
  set(CRISP_FUZZ_INCLUDES_dds_target ${CRISP_FUZZ_GRIPPER_INCLUDES})
  set(CRISP_FUZZ_LIBRARIES_dds_target crisp::dds yaml-cpp fmt::fmt)
endif()

function(crisp_fuzz_executable executable target)
  target_sources(${executable} PRIVATE ${CRISP_FUZZ_SOURCES_${target}})
  target_link_libraries(${executable} PRIVATE ${CRISP_FUZZ_LIBRARIES_${target}})
  target_include_directories(${executable} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                                                    ${CRISP_FUZZ_INCLUDES_${target}})
  target_compile_definitions(${executable} PRIVATE CRISP_DATA_DIR="${CRISP_SOURCE_DATA_DIR}")
endfunction()

# The seeds of a target kept elsewhere in the tree (a preset that ships, a test's data file),
# read where they are rather than copied into corpus/<target>: corpus/<target>.folders names
# their folders, one repository-relative folder a line ('#' starts a comment line), and
# scripts/fuzz reads the same file. A folder that is not there fails the configuration: the
# replay would skip it with a note nobody reads.
function(crisp_fuzz_seed_folders target result)
  set(list_file ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target}.folders)
  set(folders "")
  if(EXISTS ${list_file})
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${list_file})
    file(STRINGS ${list_file} lines)
    foreach(line ${lines})
      string(STRIP "${line}" line)
      if(line STREQUAL "" OR line MATCHES "^#")
        continue()
      endif()
      if(NOT IS_DIRECTORY ${CMAKE_SOURCE_DIR}/${line})
        message(FATAL_ERROR "${list_file}: ${line} is not a folder of the source tree")
      endif()
      list(APPEND folders ${CMAKE_SOURCE_DIR}/${line})
    endforeach()
  endif()
  set(${result} ${folders} PARENT_SCOPE)
endfunction()

foreach(target ${CRISP_FUZZ_TARGETS})
  add_executable(fuzz_${target}_replay fuzz_${target}.cpp replay_main.cpp)
  crisp_fuzz_executable(fuzz_${target}_replay ${target})
  if(CRISP_FUZZ)
    add_executable(fuzz_${target} fuzz_${target}.cpp)
    crisp_fuzz_executable(fuzz_${target} ${target})
    target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endif()
  crisp_fuzz_seed_folders(${target} seed_folders)
  add_test(NAME fuzz_replay_${target}
           COMMAND fuzz_${target}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target}
                   ${seed_folders} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
  set_tests_properties(fuzz_replay_${target} PROPERTIES LABELS unit)
endforeach()

# What the fuzzers found, as the error messages users get (GoogleTest, label unit).
add_executable(test_fuzz_findings test_fuzz_findings.cpp)
target_link_libraries(test_fuzz_findings PRIVATE GTest::gtest_main crisp::loop crisp::presets
                                                 crisp::can crisp::identify)
target_include_directories(test_fuzz_findings PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(test_fuzz_findings PRIVATE CRISP_DATA_DIR="${CRISP_SOURCE_DATA_DIR}")
target_precompile_headers(test_fuzz_findings REUSE_FROM crisp_test_pch)
gtest_discover_tests(test_fuzz_findings DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# blockCommaLine against yaml-cpp on every short text (a tool, not a test: minutes per run).
add_executable(yaml_check_enumeration EXCLUDE_FROM_ALL yaml_check_enumeration.cpp)
target_link_libraries(yaml_check_enumeration PRIVATE crisp::presets yaml-cpp)
