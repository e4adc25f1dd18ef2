# The output tables of the docs against the program's output table (solver/output_table.h).
add_test(NAME Docs.OutputTables
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/output_tables.py --check
                 --halfcar $<TARGET_FILE:halfcar>
                 ${PROJECT_SOURCE_DIR}/docs/spec.md ${PROJECT_SOURCE_DIR}/docs/simulation.md)
