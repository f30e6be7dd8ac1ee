# Installing crisp: the install tree and a program built against it, the Debian packages,
# bash completion and the version line.
find_program(CRISP_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)

add_test(NAME install_tree
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_install_tree.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_SOURCE_DIR} "${CRISP_SYSTEM_PYTHON}")
set_tests_properties(install_tree PROPERTIES LABELS install TIMEOUT 600)

find_program(CRISP_DPKG_DEB dpkg-deb)
if(CRISP_DPKG_DEB)
  add_test(NAME deb_package
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_deb_package.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(deb_package PROPERTIES LABELS install TIMEOUT 600)
endif()

add_test(NAME bash_completion
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_completion.sh
                 ${CMAKE_SOURCE_DIR}/cli/completion/crisp.bash $<TARGET_FILE:crisp>)
set_tests_properties(bash_completion PROPERTIES LABELS unit)

add_test(NAME version_names_the_commit
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_version.sh $<TARGET_FILE:crisp>
                 ${CMAKE_SOURCE_DIR} ${PROJECT_VERSION})
set_tests_properties(version_names_the_commit PROPERTIES LABELS unit)
