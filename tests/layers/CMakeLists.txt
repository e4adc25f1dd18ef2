# The layer rules of src/ (docs/architecture.md), checked against the module table CMake
# wrote from the halfcar_add_module() calls.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME Layers.EveryIncludeFollowsALink
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py
                 ${PROJECT_BINARY_DIR}/layers.json ${PROJECT_SOURCE_DIR}/src)
add_test(NAME Layers.CheckerFindsPlantedViolations
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py --self-test)
