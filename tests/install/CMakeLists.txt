# The installable package (cmake/grooveInstall.cmake) as a user meets it.
# install_external_project: `cmake --install` to a prefix under the build tree, then a
# project outside the tree built against it with find_package(groove) and with
# pkg-config, and run (external_project.sh).
add_test(NAME install_external_project
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/external_project.sh ${PROJECT_BINARY_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/external ${CMAKE_COMMAND} ${CMAKE_GENERATOR}
                 ${CMAKE_CXX_COMPILER})
set_tests_properties(install_external_project PROPERTIES TIMEOUT 600
                     ENVIRONMENT "OMP_WAIT_POLICY=passive")

# version_without_git: a `git archive` of HEAD configures and gets a fixed version
# (version_without_git.sh); only where the source is a git checkout.
find_package(Git QUIET)
if(GIT_FOUND AND EXISTS ${PROJECT_SOURCE_DIR}/.git)
  add_test(NAME version_without_git
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/version_without_git.sh ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/version ${CMAKE_COMMAND} ${CMAKE_GENERATOR}
                   ${PROJECT_VERSION})
  set_tests_properties(version_without_git PROPERTIES TIMEOUT 300)
endif()
