# Every include block of the tree in the order of .clang-format (clang-format on the includes
# only; scripts/setup.sh installs it).
add_test(NAME Style.IncludesInOrder
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.py ${PROJECT_SOURCE_DIR})
