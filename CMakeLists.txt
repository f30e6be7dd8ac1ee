cmake_minimum_required(VERSION 3.25)
project(crisp VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Position-independent everywhere: the Python module links the same static libraries.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(CRISP_WERROR "Treat warnings as errors" OFF)
option(CRISP_NATIVE "Optimise for this machine's CPU (-march=native); off for portable packages" ON)
set(CRISP_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined or thread")

add_compile_options(-Wall -Wextra)
if(CRISP_WERROR)
  add_compile_options(-Werror)
endif()
if(CRISP_SANITIZE)
  # Any sanitizer report fails the test that triggered it.
  add_compile_options(-fsanitize=${CRISP_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${CRISP_SANITIZE})
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)
find_package(mujoco REQUIRED)
find_package(Bullet REQUIRED CONFIG CONFIGS BulletConfig-float64.cmake)
find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(benchmark REQUIRED)
find_package(GTest REQUIRED)
find_package(Threads REQUIRED)

# Where the crisp binary finds robot descriptions when run from the build tree.
set(CRISP_SOURCE_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/datasets")

add_subdirectory(libcrisp)
add_subdirectory(sim)
add_subdirectory(firmware_loop)
add_subdirectory(identify)
add_subdirectory(cli)

enable_testing()
add_subdirectory(tests)
