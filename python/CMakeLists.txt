# The Python package crisp: pure-Python files (crisp/*.py) and the native module
# crisp._crisp. In the build tree the package is assembled in ${CRISP_PYTHON_DIR}/crisp, so
# that PYTHONPATH=${CRISP_PYTHON_DIR} imports it.
set(CRISP_PYTHON_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "Build-tree folder holding crisp/")
set(CRISP_PYTHON_EXECUTABLE ${Python3_EXECUTABLE}
    CACHE INTERNAL "The interpreter of the crisp module")
set(CRISP_PYTHON_PACKAGE ${CRISP_PYTHON_DIR}/crisp)

# Robots are assembled by the composition layer (crisp_session), as for the crisp command.
# NO_EXTRAS: no link-time optimisation (its serial link costs more than it gives here).
pybind11_add_module(crisp_python MODULE NO_EXTRAS native/bindings.cpp native/sim_robot.cpp
                    native/sim_camera_feed.cpp native/wire_camera_feed.cpp)
target_link_libraries(crisp_python PRIVATE crisp::session nlohmann_json::nlohmann_json)
set_target_properties(crisp_python PROPERTIES OUTPUT_NAME _crisp
                                              LIBRARY_OUTPUT_DIRECTORY ${CRISP_PYTHON_PACKAGE})

# The .py files, copied next to the module whenever they change.
file(GLOB CRISP_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/crisp/*.py)
set(CRISP_PYTHON_COPIES)
foreach(source ${CRISP_PYTHON_SOURCES})
  get_filename_component(name ${source} NAME)
  add_custom_command(OUTPUT ${CRISP_PYTHON_PACKAGE}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${source}
                             ${CRISP_PYTHON_PACKAGE}/${name}
                     DEPENDS ${source})
  list(APPEND CRISP_PYTHON_COPIES ${CRISP_PYTHON_PACKAGE}/${name})
endforeach()
add_custom_target(crisp_python_files DEPENDS ${CRISP_PYTHON_COPIES})
add_dependencies(crisp_python crisp_python_files)

# Where Debian's python3 looks: /usr/lib/python3/dist-packages for the prefix /usr,
# <prefix>/lib/python3.X/dist-packages elsewhere (on Debian's path for /usr/local; other
# prefixes go on PYTHONPATH). Chosen at install time, so `cmake --install --prefix P` picks
# it for P too.
set(CRISP_PYTHON_INSTALL_DIR "" CACHE STRING
    "Where `cmake --install` puts the package crisp (relative: to the prefix); empty: Debian's")
set(crisp_python_version ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR})
install(CODE "
  set(crisp_python_dir \"${CRISP_PYTHON_INSTALL_DIR}\")
  if(NOT crisp_python_dir)
    if(CMAKE_INSTALL_PREFIX STREQUAL \"/usr\")
      set(crisp_python_dir lib/python3/dist-packages)
    else()
      set(crisp_python_dir lib/python${crisp_python_version}/dist-packages)
    endif()
  endif()
  if(NOT IS_ABSOLUTE \"\${crisp_python_dir}\")
    set(crisp_python_dir \"\${CMAKE_INSTALL_PREFIX}/\${crisp_python_dir}\")
  endif()
  file(INSTALL DESTINATION \"\${crisp_python_dir}/crisp\" TYPE FILE FILES ${CRISP_PYTHON_SOURCES})
  file(INSTALL DESTINATION \"\${crisp_python_dir}/crisp\" TYPE MODULE
       FILES \"$<TARGET_FILE:crisp_python>\")
" COMPONENT runtime)
