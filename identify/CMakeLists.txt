# Friction identification from logged trajectories: log reader, differentiator,
# inverse-dynamics residuals, Ceres fit, excitation checks, preset and plot output.
find_package(Ceres REQUIRED)

file(GLOB CRISP_IDENTIFY_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(crisp_identify ${CRISP_IDENTIFY_SOURCES})
add_library(crisp::identify ALIAS crisp_identify)
target_include_directories(crisp_identify PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(crisp_identify PUBLIC crisp::core PRIVATE crisp::presets Ceres::ceres yaml-cpp fmt::fmt)
set_target_properties(crisp_identify PROPERTIES POSITION_INDEPENDENT_CODE ON)
