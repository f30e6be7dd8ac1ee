set(CRISP_VERSION_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/version.hpp)
add_custom_target(crisp_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
          -DTEMPLATE=${CMAKE_CURRENT_SOURCE_DIR}/src/version.hpp.in -DOUTPUT=${CRISP_VERSION_HEADER}
          -DPROJECT_VERSION=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/version.cmake
  BYPRODUCTS ${CRISP_VERSION_HEADER}
  COMMENT "crisp version and git commit")

# The robot catalog (datasets/robots/NAME/NAME.yaml, or --urdf) and what its presets say
# about the simulated plant and the safe state: shared by the subcommands and the Python
# module, so without CLI11.
set(CRISP_ROBOT_SOURCES src/robot_catalog.cpp src/robot_plant.cpp)
add_library(crisp_robots STATIC ${CRISP_ROBOT_SOURCES})
target_include_directories(crisp_robots PUBLIC src)
target_compile_definitions(crisp_robots PRIVATE CRISP_SOURCE_DATA_DIR="${CRISP_SOURCE_DATA_DIR}")
target_link_libraries(crisp_robots PUBLIC crisp::core crisp::presets crisp::sim crisp::loop
                                          PRIVATE yaml-cpp)

# Every subcommand, as a library so tests can reach them; the binary is main() alone.
file(GLOB CRISP_CLI_SOURCES CONFIGURE_DEPENDS src/*.cpp)
list(REMOVE_ITEM CRISP_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cpp)
foreach(source ${CRISP_ROBOT_SOURCES})
  list(REMOVE_ITEM CRISP_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/${source})
endforeach()
add_library(crisp_cli STATIC ${CRISP_CLI_SOURCES})
target_include_directories(crisp_cli PUBLIC src ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(crisp_cli PRIVATE CRISP_SOURCE_DATA_DIR="${CRISP_SOURCE_DATA_DIR}")
target_link_libraries(crisp_cli PUBLIC crisp_robots crisp::core crisp::control crisp::presets crisp::sim crisp::loop CLI11::CLI11 yaml-cpp fmt::fmt
                                       nlohmann_json::nlohmann_json benchmark::benchmark)

add_executable(crisp src/main.cpp)
target_link_libraries(crisp PRIVATE crisp_cli)
add_dependencies(crisp_cli crisp_version)
set_target_properties(crisp PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(crisp_cli PUBLIC crisp::identify crisp::can crisp::teleop crisp::record)
target_link_libraries(crisp_cli PUBLIC crisp::dds)
