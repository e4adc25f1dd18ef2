# The JSON schema of the input documents against the C++ readers: shipped files validate,
# mutated files are rejected by both the schema and `halfcar` (exit code 2), valid variations
# are accepted by both. Needs Debian's python3-jsonschema (scripts/setup.sh installs it).
add_test(NAME SpecSchema
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_schema.py
                 --schema ${PROJECT_SOURCE_DIR}/docs/spec.schema.json
                 --studies ${PROJECT_SOURCE_DIR}/studies
                 --results ${PROJECT_SOURCE_DIR}/results
                 --halfcar $<TARGET_FILE:halfcar>)
set_tests_properties(SpecSchema PROPERTIES TIMEOUT 900 LABELS schema)
