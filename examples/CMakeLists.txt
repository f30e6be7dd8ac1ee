# A program of your own against an installed crisp:
#   cmake -S examples -B build-example -DCMAKE_PREFIX_PATH=/usr/local   (the install prefix)
#   cmake --build build-example && ./build-example/step_response
cmake_minimum_required(VERSION 3.25)
project(crisp_example LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(crisp 0.1 REQUIRED)

add_executable(step_response step_response.cpp)
target_link_libraries(step_response PRIVATE crisp::core crisp::presets crisp::sim crisp::loop
                                            crisp::identify)
# The robot descriptions that came with crisp (share/crisp).
target_compile_definitions(step_response PRIVATE CRISP_DATA_DIR="${crisp_DATA_DIR}")
