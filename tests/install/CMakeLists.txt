# SPDX-License-Identifier: MIT
# The install and a find_package(petmoco) consumer (consumer/), built and run against it.
add_test(NAME install_consumer
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.sh ${PROJECT_BINARY_DIR}
          ${CMAKE_CURRENT_SOURCE_DIR}/consumer ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(install_consumer PROPERTIES LABELS "install" TIMEOUT 600)
