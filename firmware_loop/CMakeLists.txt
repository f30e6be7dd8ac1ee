# The backend interface (header only): what sim/ and the CAN backend implement.
add_library(crisp_backend INTERFACE)
add_library(crisp::backend ALIAS crisp_backend)
target_include_directories(crisp_backend INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(crisp_backend INTERFACE crisp::core)

# The real-time loop: tick, mailboxes, watchdog, faults, statistics, log ring.
file(GLOB CRISP_LOOP_SOURCES CONFIGURE_DEPENDS src/*.cpp)
if(CRISP_LOOP_SOURCES)
  add_library(crisp_loop ${CRISP_LOOP_SOURCES})
  add_library(crisp::loop ALIAS crisp_loop)
  target_include_directories(crisp_loop PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  target_link_libraries(crisp_loop PUBLIC crisp::backend crisp::control Threads::Threads
                                   PRIVATE fmt::fmt nlohmann_json::nlohmann_json)
endif()

# SocketCAN backend for MIT-protocol actuators, its codec and the emulated motor bus.
file(GLOB CRISP_CAN_SOURCES CONFIGURE_DEPENDS src/can/*.cpp)
if(CRISP_CAN_SOURCES)
  add_library(crisp_can ${CRISP_CAN_SOURCES})
  add_library(crisp::can ALIAS crisp_can)
  target_include_directories(crisp_can PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  target_link_libraries(crisp_can PUBLIC crisp::backend Threads::Threads PRIVATE crisp::presets yaml-cpp)
endif()

# Teleoperation: the leader/follower coupling of `crisp teleop` (bridge, feedback law,
# virtual operator, lockstep of two simulations, recording).
file(GLOB CRISP_TELEOP_SOURCES CONFIGURE_DEPENDS src/teleop/*.cpp)
if(CRISP_TELEOP_SOURCES)
  add_library(crisp_teleop ${CRISP_TELEOP_SOURCES})
  add_library(crisp::teleop ALIAS crisp_teleop)
  target_include_directories(crisp_teleop PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  target_link_libraries(crisp_teleop PUBLIC crisp::loop PRIVATE fmt::fmt)
endif()

# Episode recording: samples of the loop at a chosen fps, into HDF5 files in the robomimic
# layout (crisp record, --record-episodes).
find_package(HDF5 REQUIRED COMPONENTS C)
file(GLOB CRISP_RECORD_SOURCES CONFIGURE_DEPENDS src/record/*.cpp)
if(CRISP_RECORD_SOURCES)
  add_library(crisp_record ${CRISP_RECORD_SOURCES})
  add_library(crisp::record ALIAS crisp_record)
  target_include_directories(crisp_record PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  target_link_libraries(crisp_record PUBLIC crisp::loop Threads::Threads
                                     PRIVATE HDF5::HDF5 fmt::fmt)
endif()

# The network bridge of `crisp run --dds` and its client: ROS 2 wire-compatible topics over
# Cyclone DDS. The message types come from idl/ through idlc at build time (into the build
# tree: generated code is never committed).
# CRISP_DDS=ON (the default) requires Cyclone DDS; OFF builds and tests crisp without it
# (then `crisp run --dds`, `crisp topics`, `crisp bench dds` and the Python module say so).
option(CRISP_DDS "The DDS bridge (Cyclone DDS: cyclonedds-dev, cyclonedds-tools)" ON)
file(GLOB CRISP_DDS_SOURCES CONFIGURE_DEPENDS src/dds/*.cpp)
if(CRISP_DDS)
  find_package(CycloneDDS CONFIG REQUIRED)
  find_program(CRISP_IDLC idlc REQUIRED)  # Debian cyclonedds-tools
endif()
if(CRISP_DDS AND CRISP_DDS_SOURCES)
  set(CRISP_IDL_FILES builtin_interfaces std_msgs geometry_msgs sensor_msgs trajectory_msgs
                      nav_msgs)
  set(CRISP_IDL_OUT ${CMAKE_CURRENT_BINARY_DIR}/idl_generated)
  file(MAKE_DIRECTORY ${CRISP_IDL_OUT})
  set(CRISP_IDL_SOURCES)
  set(CRISP_IDL_INPUTS)
  foreach(idl ${CRISP_IDL_FILES})
    list(APPEND CRISP_IDL_INPUTS ${CMAKE_CURRENT_SOURCE_DIR}/idl/${idl}.idl)
  endforeach()
  foreach(idl ${CRISP_IDL_FILES})
    add_custom_command(
      OUTPUT ${CRISP_IDL_OUT}/${idl}.c ${CRISP_IDL_OUT}/${idl}.h
      COMMAND ${CRISP_IDLC} -I ${CMAKE_CURRENT_SOURCE_DIR}/idl -o ${CRISP_IDL_OUT}
              ${CMAKE_CURRENT_SOURCE_DIR}/idl/${idl}.idl
      DEPENDS ${CRISP_IDL_INPUTS}
      COMMENT "idlc ${idl}.idl")
    list(APPEND CRISP_IDL_SOURCES ${CRISP_IDL_OUT}/${idl}.c)
  endforeach()
  add_library(crisp_dds ${CRISP_DDS_SOURCES} ${CRISP_IDL_SOURCES})
  add_library(crisp::dds ALIAS crisp_dds)
  target_include_directories(crisp_dds PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                              $<BUILD_INTERFACE:${CRISP_IDL_OUT}>)
  # Compressed camera images (sensor_msgs/CompressedImage): Debian's libjpeg-dev, libpng-dev.
  find_package(JPEG REQUIRED)
  find_package(PNG REQUIRED)
  target_link_libraries(crisp_dds PUBLIC crisp::loop CycloneDDS::ddsc nlohmann_json::nlohmann_json
                                  PRIVATE fmt::fmt JPEG::JPEG PNG::PNG)
  set_target_properties(crisp_dds PROPERTIES POSITION_INDEPENDENT_CODE ON)  # for a Python module
else()
  message(STATUS "crisp: built without DDS (CRISP_DDS=OFF): crisp run --dds, crisp topics, "
                 "crisp bench dds and the Python module are off")
endif()

# The live view's server (crisp run --view): HTTP and WebSocket over Debian's
# libwebsockets-dev (its CMake package's targets drag in event-loop plugins we do not use, and
# its pkg-config file names an unknown module: the library and header are found directly).
find_library(CRISP_LIBWEBSOCKETS websockets REQUIRED)
# Where the page finds three.js at run time (Debian's libjs-three), served by crisp itself.
set(CRISP_THREE_JS_DIR /usr/share/javascript/three CACHE PATH "three.js of the live view (libjs-three)")
find_path(CRISP_LIBWEBSOCKETS_INCLUDE libwebsockets.h REQUIRED)
file(GLOB CRISP_VIEW_SOURCES CONFIGURE_DEPENDS src/view/*.cpp)
add_library(crisp_view ${CRISP_VIEW_SOURCES})
add_library(crisp::view ALIAS crisp_view)
target_include_directories(crisp_view PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                      PRIVATE ${CRISP_LIBWEBSOCKETS_INCLUDE})
target_link_libraries(crisp_view PUBLIC crisp::loop Threads::Threads
                                 PRIVATE ${CRISP_LIBWEBSOCKETS} fmt::fmt nlohmann_json::nlohmann_json)
