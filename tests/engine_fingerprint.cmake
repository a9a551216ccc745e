# ctest regression/the_engine_fingerprint_follows_the_engine_sources_only (cmake -P): the
# fingerprint that lets a study reuse runs across builds (cmake/EngineFingerprint.cmake) changes
# with a listed file's text and with the compiler's flags, not with a file's rewrite to the same
# text; and the build's list holds the kernel, the integrators and the run command, and nothing
# of the measurement, the studies or the verification catalogue.
# Inputs: SOURCE_DIR, BINARY_DIR, SCRATCH (a folder this test may empty).
function(fingerprint_of build out)
  execute_process(COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${SCRATCH} -DLIST_FILE=${SCRATCH}/list.txt "-DBUILD=${build}"
                          -DOUTPUT=${SCRATCH}/fingerprint.hpp -P ${SOURCE_DIR}/cmake/EngineFingerprint.cmake
                  RESULT_VARIABLE status)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "cmake/EngineFingerprint.cmake failed: ${status}")
  endif()
  file(READ ${SCRATCH}/fingerprint.hpp header)
  string(REGEX MATCH "engine_fingerprint = \"([0-9a-f]+)\"" found "${header}")
  if(NOT CMAKE_MATCH_1)
    message(FATAL_ERROR "no fingerprint in the header:\n${header}")
  endif()
  set(${out} ${CMAKE_MATCH_1} PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${SCRATCH})
file(MAKE_DIRECTORY ${SCRATCH}/src)
file(WRITE ${SCRATCH}/src/kernel.hpp "double force(double x) { return -x; }\n")
file(WRITE ${SCRATCH}/src/step.cpp "// one step\n")
file(WRITE ${SCRATCH}/list.txt "src/step.cpp\nsrc/kernel.hpp\n")
fingerprint_of("GNU 12.2.0 Release -O3" first)
file(WRITE ${SCRATCH}/src/kernel.hpp "double force(double x) { return -x; }\n")
fingerprint_of("GNU 12.2.0 Release -O3" rewritten)
if(NOT first STREQUAL rewritten)
  message(SEND_ERROR "a file rewritten with the same text changed the fingerprint: ${first} ${rewritten}")
endif()
file(WRITE ${SCRATCH}/list.txt "src/kernel.hpp\nsrc/step.cpp\n")
fingerprint_of("GNU 12.2.0 Release -O3" reordered)
if(NOT first STREQUAL reordered)
  message(SEND_ERROR "the list's order changed the fingerprint: ${first} ${reordered}")
endif()
file(WRITE ${SCRATCH}/src/kernel.hpp "double force(double x) { return -2 * x; }\n")
fingerprint_of("GNU 12.2.0 Release -O3" edited)
if(first STREQUAL edited)
  message(SEND_ERROR "an edited engine file left the fingerprint: ${first}")
endif()
fingerprint_of("GNU 12.2.0 Release -O3 -march=native" flags)
if(edited STREQUAL flags)
  message(SEND_ERROR "other compiler flags left the fingerprint: ${edited}")
endif()

# Each of the files (the arguments after `why`) must be in the list: else "FILE WHY".
function(require_listed list why)
  foreach(file IN LISTS ARGN)
    list(FIND ${list} ${file} at)
    if(at EQUAL -1)
      message(SEND_ERROR "${file} ${why}")
    endif()
  endforeach()
endfunction()

file(STRINGS ${BINARY_DIR}/generated/engine_sources.txt listed)
require_listed(listed "decides a run's frames but is not in the engine's fingerprint"
               src/physics/force_kernel.hpp src/physics/effects/cundall_strack_friction.hpp src/scene/scene.cpp
               src/io/checkpoint.cpp src/core/grains.hpp integrators/simulation.cpp integrators/velocity_leapfrog.hpp
               app/run_scene.cpp app/main.cpp CMakeLists.txt)
foreach(file IN LISTS listed)
  if(file MATCHES "^(src/measure|studies|verification|tests|bench|docs)/|^app/(study|analyse|verify)_command")
    message(SEND_ERROR "${file} does not decide a run's frames, yet it is in the engine's fingerprint")
  endif()
  if(NOT EXISTS ${SOURCE_DIR}/${file})
    message(SEND_ERROR "the engine's list names ${file}, which is not in ${SOURCE_DIR}")
  endif()
endforeach()
# The build's fingerprint (a point's measured_by) covers the engine and what measures its runs.
file(STRINGS ${BINARY_DIR}/generated/build_sources.txt built)
require_listed(built "is built into drumdem but is not in the build's fingerprint" ${listed}
               src/measure/profile.cpp src/measure/surface.cpp app/study_command.cpp app/analyse_command.cpp
               studies/study_report.cpp)
foreach(file IN LISTS built)
  if(file MATCHES "^(tests|bench|docs|scenes)/|\\.toml$")
    message(SEND_ERROR "${file} is not a source of drumdem, yet it is in the build's fingerprint")
  endif()
endforeach()
list(LENGTH listed count)
list(LENGTH built built_count)
message(STATUS "fingerprint: ${first} -> ${edited} -> ${flags}; the build's engine list: ${count} files, "
               "its whole list: ${built_count}")
