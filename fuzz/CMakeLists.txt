# The input readers' contract under arbitrary bytes (docs/testing.md, "Fuzzing").
#   HALFCAR_FUZZ=ON (clang): fuzz_<reader> are libFuzzer executables;
#   otherwise: the same targets replay the committed corpus, one ctest per reader.
add_library(halfcar_reader_outcome STATIC ${PROJECT_SOURCE_DIR}/tests/support/reader_outcome.cc)
target_include_directories(halfcar_reader_outcome PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(halfcar_reader_outcome PUBLIC halfcar_report halfcar_spec)
halfcar_set_warnings(halfcar_reader_outcome)

set(readers design study fit loop_csv)
set(enumerators kDesign kStudy kFit kLoopCsv)
foreach(reader enumerator IN ZIP_LISTS readers enumerators)
  if(HALFCAR_FUZZ)
    add_executable(fuzz_${reader} fuzz_target.cc)
    target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${reader} fuzz_target.cc replay_main.cc)
  endif()
  target_link_libraries(fuzz_${reader} PRIVATE halfcar_reader_outcome)
  target_compile_definitions(fuzz_${reader} PRIVATE HALFCAR_FUZZ_READER=${enumerator}
                             HALFCAR_STUDIES_DIR="${PROJECT_SOURCE_DIR}/studies")
  halfcar_set_warnings(fuzz_${reader})
  if(HALFCAR_BUILD_TESTS AND NOT HALFCAR_FUZZ)
    add_test(NAME Fuzz.ReplayCorpus.${reader}
             COMMAND fuzz_${reader} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${reader})
  endif()
endforeach()
