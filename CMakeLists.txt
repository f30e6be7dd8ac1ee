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

# Unity builds by default: every source of a target compiled in batches, so the heavy headers
# (Eigen, CLI11, nlohmann/json, MuJoCo) are parsed and their inline code generated once per
# batch, not once per file; a full build takes about 60 % of the time. -DCMAKE_UNITY_BUILD=OFF
# compiles file by file (quicker rebuilds of one file while editing).
if(NOT DEFINED CMAKE_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
endif()
# Batches of up to 16 sources (CMake's default is 8): each library is then one batch, the
# subcommands two, and the heavy headers are parsed a third fewer times.
if(NOT DEFINED CMAKE_UNITY_BUILD_BATCH_SIZE)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 16)
endif()

add_compile_options(-Wall -Wextra)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # In a unity batch GCC takes each source for a header and warns on a class with a member
  # of that source's anonymous namespace, which is a header's mistake, not a source's.
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-Wno-subobject-linkage>)
  # With -march=native on an AVX-512 CPU, GCC 12 warns that Eigen's AVX-512 packet code reads
  # an uninitialised register (_mm512_undefined_pd and friends in GCC's own intrinsics headers,
  # false positives: every lane is written first); machines without AVX-512 never saw them.
  # The clang trees of CI keep both warnings for crisp's own code.
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-Wno-maybe-uninitialized>
                      $<$<COMPILE_LANGUAGE:CXX>:-Wno-uninitialized>)
endif()
if(CRISP_WERROR)
  add_compile_options(-Werror)
endif()
if(CRISP_SANITIZE)
  # Any sanitizer report fails the test that triggered it.
  add_compile_options(-fsanitize=${CRISP_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${CRISP_SANITIZE})
  # UBSan's object-size check repeats AddressSanitizer's bounds checks, less precisely, and
  # keeps Eigen's accessors from inlining: identification's fits ran 2x slower with it.
  if(CRISP_SANITIZE MATCHES "address" AND CRISP_SANITIZE MATCHES "undefined")
    add_compile_options(-fno-sanitize=object-size)
  endif()
  # python3 (not instrumented) loads an AddressSanitizer build's module with the runtime
  # preloaded: the tests that run it set this environment (ThreadSanitizer: see tests/).
  if(NOT CRISP_SANITIZE MATCHES "thread")
    if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
      set(asan_runtime libclang_rt.asan-${CMAKE_SYSTEM_PROCESSOR}.so)
    else()
      set(asan_runtime libasan.so)
    endif()
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${asan_runtime}
                    OUTPUT_VARIABLE asan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
    # Python's own allocations at exit are not leaks of ours.
    set(CRISP_SANITIZER_PRELOAD_ENV "LD_PRELOAD=${asan_runtime}"
                                    "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  endif()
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
add_subdirectory(session)
add_subdirectory(cli)

# The Python module `crisp` (client of `crisp run --dds`, in-process simulated robot,
# Gymnasium-style environments), built with Debian's pybind11 against Debian's python3, over
# the composition layer (session/), as the crisp command is.
# The PATH may put another python3 (without numpy) first: prefer Debian's unless told.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the crisp module")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy QUIET)
find_package(pybind11 CONFIG QUIET)
if(Python3_FOUND AND Python3_NumPy_FOUND AND pybind11_FOUND AND TARGET crisp_dds)
  add_subdirectory(python)
else()
  message(STATUS "crisp: no Python module (needs python3-dev, python3-numpy, pybind11-dev and "
                 "the DDS bridge)")
endif()

# ---- Install: the crisp binary, the libraries for users' own programs, data, man pages ----
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(CRISP_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/crisp)
set(CRISP_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/crisp)
set(CRISP_EXPORTED_LIBRARIES)
foreach(library core control presets backend sim loop view identify can teleop dds record session)
  if(TARGET crisp_${library})
    set_target_properties(crisp_${library} PROPERTIES EXPORT_NAME ${library})
    list(APPEND CRISP_EXPORTED_LIBRARIES crisp_${library})
  endif()
endforeach()
set(CRISP_INSTALL_WITH_DDS OFF)
if(TARGET crisp_dds)
  set(CRISP_INSTALL_WITH_DDS ON)
endif()
set(CRISP_INSTALL_WITH_HDF5 OFF)
if(TARGET crisp_record)
  set(CRISP_INSTALL_WITH_HDF5 ON)
endif()
install(TARGETS crisp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
install(TARGETS ${CRISP_EXPORTED_LIBRARIES} EXPORT crispTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(headers libcrisp/include sim/include firmware_loop/include identify/include
                session/include)
  install(DIRECTORY ${headers}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT development)
endforeach()
if(TARGET crisp_dds)
  install(DIRECTORY ${CMAKE_BINARY_DIR}/firmware_loop/idl_generated/
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/crisp/dds/generated COMPONENT development
          FILES_MATCHING PATTERN "*.h")
  target_include_directories(crisp_dds PUBLIC
                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/crisp/dds/generated>)
endif()
if(CRISP_SANITIZE)
  # Instrumented static libraries need the sanitizer runtime in every program that links them.
  target_link_options(crisp_core INTERFACE -fsanitize=${CRISP_SANITIZE})
endif()
install(EXPORT crispTargets NAMESPACE crisp:: DESTINATION ${CRISP_INSTALL_CMAKEDIR}
        COMPONENT development)
configure_package_config_file(libcrisp/cmake/crispConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/crispConfig.cmake
                              INSTALL_DESTINATION ${CRISP_INSTALL_CMAKEDIR}
                              PATH_VARS CRISP_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/crispConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/crispConfig.cmake ${CMAKE_BINARY_DIR}/crispConfigVersion.cmake
        DESTINATION ${CRISP_INSTALL_CMAKEDIR} COMPONENT development)
set(CRISP_PC_CFLAGS "")
if(CRISP_NATIVE)
  set(CRISP_PC_CFLAGS "-march=native")  # as the libraries were compiled (Eigen alignment)
endif()
file(RELATIVE_PATH CRISP_PC_PREFIX_FROM_PCFILEDIR
     ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
set(CRISP_PC_LIBS "")
if(CRISP_SANITIZE)
  set(CRISP_PC_CFLAGS "${CRISP_PC_CFLAGS} -fsanitize=${CRISP_SANITIZE}")
  set(CRISP_PC_LIBS "-fsanitize=${CRISP_SANITIZE}")
endif()
configure_file(libcrisp/cmake/crisp.pc.in ${CMAKE_BINARY_DIR}/crisp.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/crisp.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig
        COMPONENT development)
install(DIRECTORY datasets/robots datasets/view DESTINATION ${CRISP_INSTALL_DATADIR} COMPONENT runtime)
install(DIRECTORY man/ DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT runtime
        FILES_MATCHING PATTERN "*.1")
install(DIRECTORY man/ DESTINATION ${CMAKE_INSTALL_MANDIR}/man5 COMPONENT runtime
        FILES_MATCHING PATTERN "*.5")
install(FILES cli/completion/crisp.bash DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
        RENAME crisp COMPONENT runtime)

# ---- Debian packages (cpack -G DEB): crisp (the tool, data, man pages, Python module) and
# libcrisp-dev (headers, static libraries, CMake package, pkg-config). For packages that
# other machines install, configure with -DCRISP_NATIVE=OFF.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME crisp)
set(CPACK_PACKAGE_VENDOR "crisp developers")
set(CPACK_PACKAGE_CONTACT "crisp developers <crisp-dev@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Compliant torque control for robot arms driven by policies")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
# Install with DESTDIR under prefix /usr, so rules that depend on the prefix (Debian's
# python3/dist-packages for /usr) see the real one.
set(CPACK_SET_DESTDIR ON)
set(CPACK_INSTALL_PREFIX /usr)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime development)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME crisp)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SECTION science)
# The shared libraries the binary links (MuJoCo, Cyclone DDS, HDF5, ...) from dpkg-shlibdeps;
# the Python module's interpreter and numpy by name.
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_DEPENDS "python3 (>= 3.11), python3 (<< 3.12), python3-numpy, libjs-three")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SUGGESTS "python3-h5py")
set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_NAME libcrisp-dev)
set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_SECTION libdevel)
# What crispConfig.cmake finds: the -dev packages of every library the static ones use.
set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_DEPENDS
    "crisp (= ${PROJECT_VERSION}), libeigen3-dev (>= 3.4), liburdfdom-dev, libtinyxml-dev, pkg-config, libyaml-cpp-dev, libfmt-dev, nlohmann-json3-dev, libmujoco-dev, libbullet-dev, libbullet-extras-dev, libceres-dev, cyclonedds-dev, libhdf5-dev, libwebsockets-dev, libavcodec-dev, libavformat-dev, libswscale-dev")
set(CPACK_COMPONENT_RUNTIME_DESCRIPTION "crisp command-line tool, robot descriptions, man pages, Python module")
set(CPACK_COMPONENT_DEVELOPMENT_DESCRIPTION "crisp libraries and headers for your own programs")
include(CPack)

enable_testing()
add_subdirectory(tests)
