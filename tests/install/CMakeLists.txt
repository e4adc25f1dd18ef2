# find_package(halfcar) from an installed tree, in a consumer project of its own.
add_test(NAME Install.ConsumerBuildsAgainstTheInstalledSolver
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.sh ${PROJECT_BINARY_DIR})
set_tests_properties(Install.ConsumerBuildsAgainstTheInstalledSolver PROPERTIES TIMEOUT 600)
