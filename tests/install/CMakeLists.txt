# Installing crisp: the install tree and a program built against it, the Debian packages,
# bash completion and the version line.
# Programs built against the installed tree use this build's compiler; python3 gets what a
# sanitizer build's module needs (CRISP_SANITIZER_PRELOAD_ENV, empty otherwise).
string(JOIN " " crisp_python_env ${CRISP_SANITIZER_PRELOAD_ENV})
set(crisp_install_test_env "CXX=${CMAKE_CXX_COMPILER}" "CRISP_TEST_PYTHON_ENV=${crisp_python_env}"
                           "CRISP_TEST_PYTHON=${CRISP_TEST_PYTHON}")

add_test(NAME install_tree
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_install_tree.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_SOURCE_DIR} "${CRISP_TEST_PYTHON}")
set_tests_properties(install_tree PROPERTIES LABELS install TIMEOUT 600
                                            ENVIRONMENT "${crisp_install_test_env}")

find_program(CRISP_DPKG_DEB dpkg-deb)
if(CRISP_DPKG_DEB)
  add_test(NAME deb_package
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_deb_package.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(deb_package PROPERTIES LABELS install TIMEOUT 600
                                             ENVIRONMENT "${crisp_install_test_env}")
endif()

add_test(NAME bash_completion
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_completion.sh
                 ${CMAKE_SOURCE_DIR}/cli/completion/crisp.bash $<TARGET_FILE:crisp>)
set_tests_properties(bash_completion PROPERTIES LABELS unit)

add_test(NAME version_names_the_commit
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_version.sh $<TARGET_FILE:crisp>
                 ${CMAKE_SOURCE_DIR} ${PROJECT_VERSION})
set_tests_properties(version_names_the_commit PROPERTIES LABELS unit)
