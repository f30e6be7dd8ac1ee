# Tests of the crisp command (cli/): through the binary, as users and their scripts see it,
# or with a subcommand registered in process. Each folder's own parts are tested there.

# crisp_add_binary_test(NAME ARGS...): crisp_add_test(NAME ARGS...) for a test that runs the
# crisp binary (CRISP_BINARY, built first) and reads its JSON summaries.
function(crisp_add_binary_test name)
  crisp_add_test(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE nlohmann_json::nlohmann_json)
  target_compile_definitions(${name} PRIVATE CRISP_BINARY="$<TARGET_FILE:crisp>")
  add_dependencies(${name} crisp)
endfunction()

crisp_add_binary_test(test_cli test_cli.cpp)

add_test(NAME man_pages COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_man_pages.sh
                                ${CMAKE_SOURCE_DIR}/man $<TARGET_FILE:crisp>)
set_tests_properties(man_pages PROPERTIES LABELS unit)

# `crisp run` through the binary, as users' scripts see it.
crisp_add_binary_test(test_run_cli test_run_cli.cpp)
if(TARGET crisp_dds)
  target_compile_definitions(test_run_cli PRIVATE CRISP_TEST_WITH_DDS=1)
endif()

# --config with --controller and --joint-prefix on run, excite and record, over the preset
# tests' data files and helpers.
crisp_add_binary_test(test_preset_file_options_cli test_preset_file_options_cli.cpp)
target_include_directories(test_preset_file_options_cli
                           PRIVATE ${CMAKE_SOURCE_DIR}/tests/libcrisp/presets)
target_compile_definitions(test_preset_file_options_cli
                           PRIVATE CRISP_PRESET_DATA_DIR="${CMAKE_SOURCE_DIR}/tests/libcrisp/presets/data")

# `crisp can monitor`, registered in process.
crisp_add_test(test_can_cli test_can_cli.cpp)
target_link_libraries(test_can_cli PRIVATE crisp_cli crisp::can yaml-cpp)

# `crisp run --backend can`, through the binary.
crisp_add_binary_test(test_can_run_cli test_can_run_cli.cpp)

# `crisp run --dds` and a client in this process, on loopback.
if(TARGET crisp_dds)
  crisp_add_binary_test(test_dds_run test_dds_run.cpp ${CMAKE_SOURCE_DIR}/cli/src/child_process.cpp)
  target_link_libraries(test_dds_run PRIVATE crisp::dds)
  target_include_directories(test_dds_run PRIVATE ${CMAKE_SOURCE_DIR}/cli/src)
endif()

# `crisp identify friction` as users run it (OPTIMIZED: the tests simulate the logs it reads).
crisp_add_binary_test(test_identify_cli test_identify_cli.cpp OPTIMIZED
                      WHOLE_SUITES IdentifyFrictionCli)
target_link_libraries(test_identify_cli PRIVATE crisp::identify crisp::presets)

# `crisp teleop`: the whole pipeline in simulation (--fast).
crisp_add_binary_test(test_teleop_cli test_teleop_cli.cpp)

# The simulator's cameras: listed by crisp info, chosen with --camera, rendered into episodes.
crisp_add_binary_test(test_camera_cli test_camera_cli.cpp ${CRISP_RENDERING_TEST_ENVIRONMENT})
# --image-size: the frames resampled to the policy's size.
crisp_add_binary_test(test_image_size_cli test_image_size_cli.cpp ${CRISP_RENDERING_TEST_ENVIRONMENT})

# --video on run, teleop, record and bench grasp: the MP4 decoded back by FFmpeg's libraries.
crisp_add_binary_test(test_video_cli test_video_cli.cpp ${CRISP_RENDERING_TEST_ENVIRONMENT})
find_package(ZLIB REQUIRED)
target_link_libraries(test_video_cli PRIVATE PkgConfig::FFMPEG ZLIB::ZLIB)

# `crisp bench cameras` at small durations: its figures consistent, bad usage named.
crisp_add_binary_test(test_bench_cameras test_bench_cameras.cpp ${CRISP_RENDERING_TEST_ENVIRONMENT})

# `crisp record` and `crisp run --record-episodes` (--fast), the files read back by h5py.
crisp_add_binary_test(test_record_cli test_record_cli.cpp)

# `crisp bench controllers` tracking part through the binary: presets reach random targets,
# the torque rate limit holds, the JSON and the SVG figure.
crisp_add_binary_test(test_bench_tracking test_bench_tracking.cpp WHOLE_SUITES BenchTracking)

# `crisp bench faults` through the binary: every case meets its expectation (checked here a
# second time, case by case), and a wrong expectation makes the command fail.
crisp_add_binary_test(test_fault_campaign test_fault_campaign.cpp)
if(TARGET crisp_dds)
  target_compile_definitions(test_fault_campaign PRIVATE CRISP_TEST_WITH_DDS=1)
endif()

# The short soak: `crisp run` 30 s in real time with a log; every tick has its row. Label
# soak (not unit): it takes its 30 s whatever the machine.
add_executable(test_soak test_soak.cpp)
target_link_libraries(test_soak PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_include_directories(test_soak PRIVATE ${CRISP_TEST_SUPPORT_DIR})
target_compile_definitions(test_soak PRIVATE CRISP_BINARY="$<TARGET_FILE:crisp>")
add_dependencies(test_soak crisp)
add_test(NAME soak_short COMMAND test_soak)
set_tests_properties(soak_short PROPERTIES LABELS soak TIMEOUT 180 COST 100)

# What an adversarial user found (issue 18): hostile files and option values, through the binary.
crisp_add_binary_test(test_hostile_input_cli test_hostile_input_cli.cpp)

# `crisp law` through the binary: the golden vectors of the original's law
# (../shared/reference) one tick and tick by tick, the JSON and text contracts, bad input.
crisp_add_binary_test(test_law_cli test_law_cli.cpp)
target_compile_definitions(test_law_cli
                           PRIVATE CRISP_SHARED_REFERENCE="${CMAKE_SOURCE_DIR}/../shared/reference")

# The hand through the binary: the pick-and-place demo, bench grasp, a recorded episode of it,
# gripper targets on stdin.
crisp_add_binary_test(test_pick_and_place_cli test_pick_and_place_cli.cpp)

# The live view through the binary without a browser: --view-control's validation, another
# site's page refused, teleop --view, crisp view FILE's frames and its errors for bad files.
# It renders the simulator's cameras (--camera): Mesa's leaks at exit, as for test_camera_cli.
crisp_add_binary_test(test_view_cli test_view_cli.cpp ${CMAKE_SOURCE_DIR}/cli/src/child_process.cpp
                      ${CRISP_RENDERING_TEST_ENVIRONMENT})
target_include_directories(test_view_cli PRIVATE ${CMAKE_SOURCE_DIR}/cli/src)
target_link_libraries(test_view_cli PRIVATE crisp::core)

# `crisp run --view` in headless Chromium (Debian's chromium): the page shows the run's ticks
# and tracking error, and its screenshot the arm where its 3D view puts it. Release trees
# only: the sanitizer trees' runs would test Chromium's patience, not crisp's code (the
# view's server is tested there without a browser: tests/firmware_loop/view).
if(NOT CRISP_SANITIZE)
  add_test(NAME ViewBrowser COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_view_browser.py
                                    $<TARGET_FILE:crisp> ${CMAKE_CURRENT_BINARY_DIR}/view_browser)
  set_tests_properties(ViewBrowser PROPERTIES LABELS unit TIMEOUT 180 COST 50)
  # `crisp view FILE`: a log's and an episode's replay in the browser (ticks, slider, play).
  add_test(NAME ViewReplayBrowser
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_view_replay_browser.py
                   $<TARGET_FILE:crisp> ${CMAKE_CURRENT_BINARY_DIR}/view_replay_browser)
  set_tests_properties(ViewReplayBrowser PROPERTIES LABELS unit TIMEOUT 240 COST 50)
endif()

# Cameras on the wire: `crisp run --dds --camera` read by a ROS 2-style subscriber, and
# `crisp record --wire-camera` fed by camera drivers written in the test (Image, PNG
# CompressedImage), the episodes read back by h5py.
if(TARGET crisp_dds)
  find_package(PNG REQUIRED)
  crisp_add_binary_test(test_wire_cameras test_wire_cameras.cpp
                        ${CMAKE_SOURCE_DIR}/cli/src/child_process.cpp
                        ${CRISP_RENDERING_TEST_ENVIRONMENT})
  target_link_libraries(test_wire_cameras PRIVATE crisp::dds PNG::PNG)
  target_include_directories(test_wire_cameras PRIVATE ${CMAKE_SOURCE_DIR}/cli/src)
endif()
