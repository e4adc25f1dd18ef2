find_package(Python3 REQUIRED COMPONENTS Interpreter)
# find_package(halfcar) from an installed tree, in consumer projects of their own: the C++
# guide's examples and the CAREX collection by the Schur route, installed under a scratch
# prefix and then moved (run_consumer.sh).
add_test(NAME Install.ConsumersBuildAndFindThePluginsWhereverTheTreeIs
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR} ${CMAKE_INSTALL_PREFIX})
set_tests_properties(Install.ConsumersBuildAndFindThePluginsWhereverTheTreeIs PROPERTIES
                     TIMEOUT 1200)
# docs/cpp.md quotes every file of examples/cpp as it is (the files are what the consumer
# builds).
add_test(NAME Install.CppGuideQuotesTheExamples
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_cpp_guide.py
                 ${PROJECT_SOURCE_DIR})
add_test(NAME Install.CppGuideCheckerFindsPlantedDifferences
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_cpp_guide.py
                 --self-test)
