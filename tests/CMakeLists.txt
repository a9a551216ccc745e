# The threaded kernel under ThreadSanitizer (label tsan; scripts/tsan.sh), only in a DRUMDEM_TSAN
# build with clang++. The kernel's threads are its own team (physics/thread_team.hpp: std::thread
# and std::atomic, which TSan sees as they are); the Archer tool (libarcher, OMP_TOOL_LIBRARIES)
# would tell TSan about libomp's barriers for any OpenMP region (libgomp, g++'s, tells it
# nothing, and every barrier would be reported as a race). The kernel's check is linked against drumdem_core only
# (tests/tsan_kernel.cpp); the study's check runs the drumdem binary. A TSan build is these two
# checks alone: the other tests are the release and ASan builds'.
if(DRUMDEM_TSAN)
  find_library(DRUMDEM_ARCHER archer HINTS /usr/lib/llvm-14/lib /usr/lib/llvm-15/lib /usr/lib/llvm-16/lib)
  if(NOT DRUMDEM_ARCHER OR NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "DRUMDEM_TSAN needs clang++ and libarcher (libomp-dev): found compiler "
                        "${CMAKE_CXX_COMPILER_ID}, archer '${DRUMDEM_ARCHER}'; use the tsan preset (scripts/tsan.sh)")
  endif()
  add_executable(tsan_kernel tsan_kernel.cpp)
  target_link_libraries(tsan_kernel PRIVATE drumdem_core)
  target_include_directories(tsan_kernel PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(tsan_kernel PRIVATE DRUMDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set(tsan_test tsan/the_threaded_kernel_with_contact_history_has_no_data_race_and_the_same_bits_on_1_2_and_3_threads)
  add_test(NAME ${tsan_test} COMMAND tsan_kernel)
  set(tsan_environment
    "TSAN_OPTIONS=halt_on_error=1:ignore_noninstrumented_modules=1:second_deadlock_stack=1;OMP_TOOL_LIBRARIES=${DRUMDEM_ARCHER};ARCHER_OPTIONS=verbose=1;OMP_WAIT_POLICY=PASSIVE")
  set_tests_properties(${tsan_test} PROPERTIES LABELS tsan ENVIRONMENT "${tsan_environment}")
  # The study's own threads (one worker per --jobs point, app/study_command.cpp), hand-written
  # with std::thread: a two-point study on two jobs, run by the TSan build of drumdem, whose
  # points' `drumdem run` processes are TSan builds too, each on two threads with every loop
  # threaded (DRUMDEM_PARALLEL_GRAINS=1: the small drum is below the usual threshold). Both points
  # must be completed and no point's log may hold a TSan report (a run that reported after its
  # run.json was written would otherwise pass). Broken on purpose (scripts/mutations/tsan/): caught.
  set(tsan_study tsan/two_study_points_at_once_have_no_data_race_in_the_study_or_its_runs)
  set(tsan_study_dir ${CMAKE_CURRENT_BINARY_DIR}/tsan-study)
  add_test(NAME ${tsan_study} COMMAND sh -c
    "rm -rf '${tsan_study_dir}' && '$<TARGET_FILE:drumdem>' study '${CMAKE_CURRENT_SOURCE_DIR}/tsan/two-points-at-once.toml' --out '${tsan_study_dir}' --jobs 2 --threads 2 --quiet && test $(grep -c ',completed,' '${tsan_study_dir}/points.csv') -eq 2 && ! grep -l ThreadSanitizer '${tsan_study_dir}'/points/*/run.log")
  set_tests_properties(${tsan_study} PROPERTIES LABELS tsan ENVIRONMENT "${tsan_environment};DRUMDEM_PARALLEL_GRAINS=1")
  # The workers' error path: the second point's folder is a file, so its worker throws (at once:
  # the longest point, twice the other's steps, is handed out first) while the other worker
  # starts or runs the first point; the thrower keeps the error under the lock and asks the other
  # to stop, and the study fails naming the folder. The first point must have been stopped (an
  # interrupted point writes no point.json), and nothing printed may hold a TSan report
  # (halt_on_error would fail the study too, but with TSan's exit code 66, not 1).
  set(tsan_study_error tsan/a_study_worker_that_throws_stops_the_other_without_a_data_race)
  set(tsan_error_dir ${CMAKE_CURRENT_BINARY_DIR}/tsan-study-error)
  add_test(NAME ${tsan_study_error} COMMAND sh -c
    "rm -rf '${tsan_error_dir}' && mkdir -p '${tsan_error_dir}/points' && touch '${tsan_error_dir}/points/p0001_dt-5e-05_seed-1' && { '$<TARGET_FILE:drumdem>' study '${CMAKE_CURRENT_SOURCE_DIR}/tsan/two-points-at-once.toml' --out '${tsan_error_dir}' --jobs 2 --threads 2 --quiet >'${tsan_error_dir}.log' 2>&1; test $? -eq 1; } && grep -q 'drumdem: error: .*p0001_dt-5e-05_seed-1' '${tsan_error_dir}.log' && test ! -e '${tsan_error_dir}/points/p0000_dt-1e-04_seed-1/point.json' && ! cat '${tsan_error_dir}.log' '${tsan_error_dir}'/points/*/run.log 2>/dev/null | grep -q ThreadSanitizer")
  set_tests_properties(${tsan_study_error} PROPERTIES LABELS tsan ENVIRONMENT "${tsan_environment};DRUMDEM_PARALLEL_GRAINS=1")
  return()
endif()

# Tests by tier (ctest labels): unit (fast), verification (analytic references, seconds),
# regression (the golden file), study; and, on each case that starts the drumdem binary (a
# boost::unit_test::label("integration") decorator), integration. Every Boost.Test case is
# registered as its own ctest test; `ctest -L integration` runs the command-line tests alone.
# The Boost.Test module (main, the label lister) is compiled once for every test executable.
# ctest runs two tests at once (-j2 on two cores) and most of them start drumdem, which threads
# on every core: OpenMP threads that spin at each barrier while another process holds the core
# (libgomp's default wait policy) made the thread tests 3x slower when two ran together (118 s
# for three of them, 37 s with PASSIVE, measured 2026-12-18). Threads sleep at a barrier in tests
# (the kernel's own thread team, physics/thread_team.hpp, reads the same variable).
set(drumdem_test_environment OMP_WAIT_POLICY=PASSIVE)
add_library(drumdem_test_main OBJECT test_main.cpp)
target_link_libraries(drumdem_test_main PRIVATE Boost::unit_test_framework)
target_compile_definitions(drumdem_test_main PRIVATE BOOST_TEST_DYN_LINK)
function(drumdem_test name labels)
  set(sources ${ARGN})
  list(REMOVE_ITEM sources test_main.cpp)
  add_executable(${name} ${sources} $<TARGET_OBJECTS:drumdem_test_main>)
  target_link_libraries(${name} PRIVATE drumdem_app Boost::unit_test_framework)
  target_compile_definitions(${name} PRIVATE BOOST_TEST_DYN_LINK)
  target_compile_definitions(${name} PRIVATE DRUMDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             DRUMDEM_BINARY="$<TARGET_FILE:drumdem>")
  set(listing ${CMAKE_CURRENT_BINARY_DIR}/${name}_tests.cmake)
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND ${CMAKE_COMMAND} -DTEST_EXECUTABLE=$<TARGET_FILE:${name}> -DTEST_PREFIX=${name}/
            -DTEST_LABELS=${labels} -DOUTPUT_FILE=${listing} -DWORKING_DIRECTORY=${CMAKE_CURRENT_BINARY_DIR}
            -DTEST_ENVIRONMENT=${drumdem_test_environment}
            -P ${PROJECT_SOURCE_DIR}/cmake/BoostTestDiscover.cmake
    BYPRODUCTS ${listing} VERBATIM)
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${listing})
  add_dependencies(${name} drumdem)
endfunction()

drumdem_test(test_effects unit test_main.cpp test_effects.cpp)
drumdem_test(test_kernel unit test_main.cpp test_kernel.cpp)
drumdem_test(test_scene unit test_main.cpp test_scene.cpp)
drumdem_test(test_run unit test_main.cpp test_run.cpp)
drumdem_test(test_collision verification test_main.cpp test_collision.cpp)
drumdem_test(test_verify verification test_main.cpp test_verify.cpp)
drumdem_test(test_regression regression test_main.cpp test_regression.cpp)
drumdem_test(test_measure unit test_main.cpp test_measure.cpp)
drumdem_test(test_restart unit test_main.cpp test_restart.cpp)
drumdem_test(test_study study test_main.cpp test_study.cpp)
drumdem_test(test_bad_input unit test_main.cpp test_bad_input.cpp)
drumdem_test(test_readers unit test_main.cpp test_readers.cpp)
drumdem_test(test_richardson unit test_main.cpp test_richardson.cpp)
drumdem_test(test_static_friction unit test_main.cpp test_static_friction.cpp)
# g++ 12 warns -Wrestrict inside libstdc++'s std::string (char_traits.h) where it inlines
# Boost.Test's names of the data-driven cases here: GCC's bug 105329, a false positive, which
# appeared once ForceKernel::compute was flattened (its inlining moves the unit's other choices).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(test_static_friction.cpp PROPERTIES COMPILE_OPTIONS -Wno-restrict)
endif()
drumdem_test(test_threads unit test_main.cpp test_threads.cpp small_drum_steps_euler_trapezoid.cpp
             small_drum_steps_leapfrogs.cpp small_drum_steps_predicted_leapfrogs.cpp)
drumdem_test(test_claims unit test_main.cpp test_claims.cpp)
drumdem_test(test_grain_order unit test_main.cpp test_grain_order.cpp)
# Slip-only runs (every scheme, a cohesive and a two-grain run) stay bit-identical to the stored
# digests of their frames (the grains kept in fill order, run.sort_every = 0), and one run with the
# default re-sorting into cell order to its own digest: scripts/fingerprint.sh. Recorded again when
# the slip-only friction took its direction as sign(u . t) t instead of u/|u| (the same force to
# roundoff, tests/test_effects.cpp); the two-grain run, head-on, has no slip and kept its digest,
# which dates from commit da5a791, before static friction was added.
add_test(NAME regression/slip_only_runs_match_their_stored_frame_digests
         COMMAND sh -c "bash '${PROJECT_SOURCE_DIR}/scripts/fingerprint.sh' '${PROJECT_BINARY_DIR}' runs | diff '${PROJECT_SOURCE_DIR}/tests/golden/slip-only-runs.txt' -"
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(regression/slip_only_runs_match_their_stored_frame_digests PROPERTIES LABELS "regression;integration"
                     ENVIRONMENT ${drumdem_test_environment})
# The engine's fingerprint, by which a study reuses runs across builds (cmake/EngineFingerprint.cmake).
add_test(NAME regression/the_engine_fingerprint_follows_the_engine_sources_only
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBINARY_DIR=${PROJECT_BINARY_DIR}
                 -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/engine-fingerprint-test -P ${CMAKE_CURRENT_SOURCE_DIR}/engine_fingerprint.cmake)
set_tests_properties(regression/the_engine_fingerprint_follows_the_engine_sources_only PROPERTIES LABELS "unit")
# Every deliberate mutation still applies to the code (scripts/mutation-check.sh runs them; a
# patch whose context has drifted would only be found there, as "PATCH DOES NOT APPLY", and eight
# had drifted unnoticed by 2026-12-18). Skipped outside a git checkout.
add_test(NAME regression/every_mutation_patch_still_applies
         COMMAND sh -c "git rev-parse --is-inside-work-tree >/dev/null 2>&1 || exit 77; s=0; for p in scripts/mutations/*.patch scripts/mutations/tsan/*.patch; do git apply --check \"$p\" || { echo \"does not apply: $p\"; s=1; }; done; exit $s"
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(regression/every_mutation_patch_still_applies PROPERTIES SKIP_RETURN_CODE 77 LABELS "regression")
if(MPI_CXX_FOUND)
  target_compile_definitions(test_study PRIVATE DRUMDEM_WITH_MPI)
else()
  # The two-rank test is compiled only with MPI. Without it, a stand-in of the same name says so
  # and exits with ctest's skip code, so that a build without MPI reports the test as skipped
  # ("Not Run ... Skipped" in the summary) instead of passing without it.
  set(mpi_test test_study/study/two_mpi_ranks_give_the_same_results_as_one_process)
  message(STATUS "MPI not found: ${mpi_test} will be reported as skipped")
  add_test(NAME ${mpi_test}
           COMMAND sh -c "echo 'skipped: MPI not found (drumdem built without MPI): no distributed study to compare'; exit 77")
  set_tests_properties(${mpi_test} PROPERTIES SKIP_RETURN_CODE 77 LABELS "study;integration")
endif()

# Faults of the disk and the process (label faults): drumdem runs under a preloaded library that
# fills the disk, takes the directory's write permission away or kills the process at a chosen
# rename (faults/fault_injection.cpp); not run under the sanitizers, whose runtime must come first.
add_library(drumdem_fault_injection MODULE faults/fault_injection.cpp)
target_link_libraries(drumdem_fault_injection PRIVATE ${CMAKE_DL_LIBS})
drumdem_test(test_faults faults test_main.cpp test_faults.cpp)
target_compile_definitions(test_faults PRIVATE DRUMDEM_FAULT_LIBRARY="$<TARGET_FILE:drumdem_fault_injection>")
add_dependencies(test_faults drumdem_fault_injection)
