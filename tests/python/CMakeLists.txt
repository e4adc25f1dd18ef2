# The Python package's tests (pytest, Debian's python3-pytest), against the CLI's output. Each
# test file is one ctest test; the interpreter is the one the module was built for.
set(python_tests
  Api        test_api.py
  Studies    test_studies.py
  Concurrency test_concurrency.py
  Examples   test_examples.py
  References test_references.py
  Install    test_install.py)

# What the tests and examples import; without one of them a test would fail on import or skip.
set(python_test_modules pytest numpy pandas scipy matplotlib distributed nbformat nbclient
                        ipykernel)
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c "import importlib.util, sys; print(' '.join(m for m in sys.argv[1:] if importlib.util.find_spec(m) is None), end='')"
          ${python_test_modules}
  OUTPUT_VARIABLE python_missing_modules RESULT_VARIABLE python_status)
if(NOT python_status EQUAL 0)
  set(python_missing_modules "${python_test_modules}")
endif()
set(python_modules_found TRUE)
if(python_missing_modules)
  set(python_modules_found FALSE)
endif()
halfcar_optional_component("Python test modules" ${python_modules_found}
                           "missing: ${python_missing_modules}; scripts/setup.sh installs them")

set(python_environment
  "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "PYTHONDONTWRITEBYTECODE=1"
  "HALFCAR_BINARY=$<TARGET_FILE:halfcar>" "HALFCAR_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "HALFCAR_BUILD_DIR=${PROJECT_BINARY_DIR}" "HALFCAR_CMAKE=${CMAKE_COMMAND}"
  "HALFCAR_PYTHON_INSTALL_DIR=${HALFCAR_PYTHON_INSTALL_DIR}" "MPLBACKEND=Agg")
set(python_environment_modification "")
if(HALFCAR_SANITIZE)
  # The interpreter is not built with the sanitizer: it preloads the runtime, which must come
  # before every other library, and the C++ runtime (cmake/HalfcarSanitize.cmake), to load
  # the sanitized extension (and so does every process it starts: a notebook's kernel,
  # dask's workers). Its leaks are the interpreter's own (CPython
  # does not free its objects at exit), so the leak check is off here; the C++ tests check the
  # library's.
  list(APPEND python_environment "LD_PRELOAD=${HALFCAR_PRELOAD}")
  list(APPEND python_environment_modification "ASAN_OPTIONS=string_append::detect_leaks=0")
endif()

while(python_tests)
  list(POP_FRONT python_tests name file)
  add_test(NAME Python.${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/${file})
  set_tests_properties(Python.${name} PROPERTIES
    TIMEOUT 900
    LABELS python
    ENVIRONMENT "${python_environment}"
    ENVIRONMENT_MODIFICATION "${python_environment_modification}")
  if(HALFCAR_REQUIRE_ALL)
    # A skipped test is a test left out.
    set_tests_properties(Python.${name} PROPERTIES FAIL_REGULAR_EXPRESSION "[0-9]+ skipped")
  endif()
endwhile()
