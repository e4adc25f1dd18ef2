# The Python package's tests (pytest, Debian's python3-pytest), against the CLI's output. Each
# test file is one ctest test; the interpreter is the one the module was built for.
set(python_tests
  Api        test_api.py
  Studies    test_studies.py
  Concurrency test_concurrency.py
  Examples   test_examples.py
  References test_references.py
  Install    test_install.py)
while(python_tests)
  list(POP_FRONT python_tests name file)
  add_test(NAME Python.${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/${file})
  set_tests_properties(Python.${name} PROPERTIES
    TIMEOUT 900
    LABELS python
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;HALFCAR_BINARY=$<TARGET_FILE:halfcar>;HALFCAR_SOURCE_DIR=${PROJECT_SOURCE_DIR};HALFCAR_BUILD_DIR=${PROJECT_BINARY_DIR};HALFCAR_CMAKE=${CMAKE_COMMAND};HALFCAR_PYTHON_INSTALL_DIR=${HALFCAR_PYTHON_INSTALL_DIR};MPLBACKEND=Agg")
endwhile()
# Its timing (two threads against one) needs the machine to itself.
set_tests_properties(Python.Concurrency PROPERTIES RUN_SERIAL TRUE)
