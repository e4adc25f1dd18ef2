# The literal reference values of the tests are what tests/reference/reference_values.py
# prints by an independent route (SciPy, the standard's formulas, the script that made the
# data): a value changed in a test without its script fails here.
add_test(NAME Provenance.ReferenceValuesAreTheirScriptsOutput
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/reference_values.py --check)
