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
  target_link_libraries(crisp_can PUBLIC crisp::backend Threads::Threads PRIVATE yaml-cpp)
endif()
