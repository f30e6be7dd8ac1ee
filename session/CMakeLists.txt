# The composition layer: the one place where a robot name (or URDF), a preset, a backend
# choice and options become a running robot: the robot catalog and its data folder, the
# spec -> rig step (model, parameters, limits, home, backend, safety) and the sessions that
# own the loop, the log writer, the target sources, the network bridge and the recording.
# Every command (cli/) and the Python module (python/) use it; nothing below it knows it.
file(GLOB CRISP_SESSION_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(crisp_session STATIC ${CRISP_SESSION_SOURCES})
add_library(crisp::session ALIAS crisp_session)
target_include_directories(crisp_session PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_compile_definitions(crisp_session PRIVATE CRISP_SOURCE_DATA_DIR="${CRISP_SOURCE_DATA_DIR}"
                                                   CRISP_THREE_JS_DIR="${CRISP_THREE_JS_DIR}")
target_link_libraries(crisp_session
  PUBLIC crisp::core crisp::control crisp::presets crisp::sim crisp::loop crisp::can
         crisp::teleop crisp::record crisp::view nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp fmt::fmt)
# --video: H.264 in MP4 through FFmpeg's libraries (Debian's libavcodec has libx264), linked by
# path so the exported static library needs no imported target of ours (PkgConfig::FFMPEG is
# for the tests, which decode the files back).
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET GLOBAL libavcodec libavformat libavutil libswscale)
target_include_directories(crisp_session PRIVATE ${FFMPEG_INCLUDE_DIRS})
target_link_libraries(crisp_session PRIVATE ${FFMPEG_LINK_LIBRARIES})
# The DDS bridge when this build has it (CRISP_DDS): without it `--dds` is refused by name.
if(TARGET crisp_dds)
  target_link_libraries(crisp_session PUBLIC crisp::dds)
  target_compile_definitions(crisp_session PUBLIC CRISP_WITH_DDS=1)
endif()
