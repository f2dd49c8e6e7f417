# Installing, as a user does it: `cmake --install` into a scratch prefix (install_test.sh), and
# the Debian package built by CPack, installed with dpkg (deb_test.sh; it needs root or sudo).
# Both serve the viewer from a folder outside the repository.
if(NOT TARGET huddle)
  return()
endif()
add_test(NAME InstallTest
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR})
add_test(NAME DebianPackageTest
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deb_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(InstallTest DebianPackageTest PROPERTIES TIMEOUT 300 LABELS "install;slow")
# Both read what the build wrote (the man pages) and the package is made from the same files.
set_tests_properties(DebianPackageTest PROPERTIES RUN_SERIAL TRUE)
