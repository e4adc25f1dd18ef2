# The commands under valgrind's memcheck, which reports reads of memory never written: a
# result that then depends on what the heap held before, which the sanitizer pass cannot see
# (AddressSanitizer does not track initialization). On the Release build; labelled `long`
# so that the sanitizer pass, whose binaries valgrind cannot run, skips them.
if(HALFCAR_SANITIZE)
  return()
endif()
find_program(HALFCAR_VALGRIND valgrind)
if(NOT HALFCAR_VALGRIND)
  message(FATAL_ERROR "valgrind not found: the memcheck tests need it (scripts/setup.sh installs it)")
endif()
set(memcheck ${HALFCAR_VALGRIND} --error-exitcode=3 --quiet
    --suppressions=${CMAKE_CURRENT_SOURCE_DIR}/valgrind.supp)
set(out ${CMAKE_CURRENT_BINARY_DIR})
set(halfcar $<TARGET_FILE:halfcar>)
add_test(NAME Memcheck.EvaluateWithEveryGradient
         COMMAND ${memcheck} ${halfcar} evaluate ${PROJECT_SOURCE_DIR}/studies/seed_vehicle.json
                 --gradient all -o ${out}/evaluate.json)
add_test(NAME Memcheck.Simulate
         COMMAND ${memcheck} ${halfcar} simulate ${CMAKE_CURRENT_SOURCE_DIR}/memcheck_design.json
                 --quiet --threads 2 -o ${out}/simulate.json)
# A fresh output directory each time: a rerun would take every design from the store.
add_test(NAME Memcheck.SweepStudy
         COMMAND sh -c "rm -rf '${out}/sweep' && exec \"$@\"" memcheck
                 ${memcheck} ${halfcar} run ${CMAKE_CURRENT_SOURCE_DIR}/memcheck_sweep.json
                 --out ${out}/sweep --quiet --threads 2)
add_test(NAME Memcheck.Fit
         COMMAND ${memcheck} ${halfcar} fit ${PROJECT_SOURCE_DIR}/studies/fit_example.json
                 -o ${out}/fit/fit.json)
# Campaign designs whose Anderson history turns collinear (a read of never-computed memory
# once made their solutions depend on the heap); the bits are compared natively only.
add_test(NAME Memcheck.HardDesignsSolvedTwice
         COMMAND ${CMAKE_COMMAND} -E env HALFCAR_UNDER_VALGRIND=1
                 ${memcheck} $<TARGET_FILE:statistical_linearization_test>
                 --gtest_filter=StatisticalLinearization.SameDesignGivesTheSameBitsWhateverRanBefore)
set_tests_properties(Memcheck.EvaluateWithEveryGradient Memcheck.Simulate Memcheck.SweepStudy
                     Memcheck.Fit Memcheck.HardDesignsSolvedTwice PROPERTIES LABELS "memcheck;long" TIMEOUT 900)
