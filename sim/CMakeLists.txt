# Reference engines (Bullet, MuJoCo) for cross-validation, and the MuJoCo plant.
file(GLOB CRISP_SIM_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(crisp_sim ${CRISP_SIM_SOURCES})
add_library(crisp::sim ALIAS crisp_sim)
target_include_directories(crisp_sim PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# Bullet's config gives old-style variables only; its double-precision ABI needs the define.
target_include_directories(crisp_sim SYSTEM PRIVATE ${BULLET_ROOT_DIR}/${BULLET_INCLUDE_DIR})
target_compile_definitions(crisp_sim PRIVATE BT_USE_DOUBLE_PRECISION)
target_link_directories(crisp_sim PRIVATE ${BULLET_ROOT_DIR}/${BULLET_LIBRARY_DIRS})
target_link_libraries(crisp_sim PUBLIC crisp::core crisp::backend crisp::control mujoco::mujoco
                          PRIVATE ${BULLET_LIBRARIES})

# Offscreen rendering of the cameras: EGL on Mesa's surfaceless platform (no display, no GPU),
# or OSMesa where EGL is missing (CRISP_RENDER_EGL / CRISP_RENDER_OSMESA; README, Cameras).
find_package(OpenGL COMPONENTS OpenGL EGL)
if(OpenGL_EGL_FOUND AND TARGET OpenGL::OpenGL)
  target_link_libraries(crisp_sim PRIVATE OpenGL::EGL OpenGL::OpenGL)
  target_compile_definitions(crisp_sim PRIVATE CRISP_RENDER_EGL=1)
  set(CRISP_RENDERER "EGL (Mesa surfaceless)" CACHE INTERNAL "")
else()
  pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
  if(OSMESA_FOUND)
    target_link_libraries(crisp_sim PRIVATE PkgConfig::OSMESA)
    target_compile_definitions(crisp_sim PRIVATE CRISP_RENDER_OSMESA=1)
    set(CRISP_RENDERER "OSMesa" CACHE INTERNAL "")
  else()
    set(CRISP_RENDERER "none" CACHE INTERNAL "")
  endif()
endif()
message(STATUS "crisp: cameras render with ${CRISP_RENDERER}")
