# The commands under valgrind's memcheck. It reports memory used before it was written once
# the value reaches a branch, an address or a system call (a result that then depends on
# what the heap held before); AddressSanitizer does not track initialization. Optimized
# builds only (a Debug build under valgrind takes far too long); the sanitizer build's
# binaries cannot run under valgrind at all.
option(HALFCAR_MEMCHECK "Run the memcheck tests (valgrind) with an optimized build" ON)
if(NOT HALFCAR_MEMCHECK OR HALFCAR_SANITIZE)
  return()
endif()
if(NOT CMAKE_BUILD_TYPE MATCHES "^(Release|RelWithDebInfo)$")
  message(STATUS "memcheck tests: off for build type '${CMAKE_BUILD_TYPE}' (Release or RelWithDebInfo only)")
  return()
endif()
find_program(HALFCAR_VALGRIND valgrind)
if(NOT HALFCAR_VALGRIND)
  message(FATAL_ERROR "valgrind not found: scripts/setup.sh installs it; or configure with "
                      "-DHALFCAR_MEMCHECK=OFF to build without the memcheck tests")
endif()
# Exit code 99 for a memcheck error: halfcar's own are 2 (input) and 3 (numerical failure).
# A block no pointer reaches at exit (a definite leak, direct or indirect) is an error too;
# blocks still reachable through globals (the plugins' libraries, kept loaded for the life of
# the process, and their caches) are not leaks.
set(memcheck ${HALFCAR_VALGRIND} --error-exitcode=99 --track-origins=yes --quiet
    --leak-check=full --show-leak-kinds=definite,indirect
    --errors-for-leak-kinds=definite,indirect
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
# once made their solutions depend on the heap): solved twice, bit for bit, at valgrind's
# addresses.
add_test(NAME Memcheck.HardDesignsSolvedTwice
         COMMAND ${memcheck} $<TARGET_FILE:statistical_linearization_test>
                 --gtest_filter=StatisticalLinearization.SameDesignGivesTheSameBitsWhateverRanBefore)
# `long`: the sanitizer pass excludes these by label too.
set_tests_properties(Memcheck.EvaluateWithEveryGradient Memcheck.Simulate Memcheck.SweepStudy
                     Memcheck.Fit Memcheck.HardDesignsSolvedTwice PROPERTIES
                     LABELS "memcheck;long" TIMEOUT 900)
