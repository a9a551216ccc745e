cmake_minimum_required(VERSION 3.25)
project(drumdem VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the kernel's throughput is part of what this toolkit reports.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# Warnings as errors: off by default, so a compiler version that warns about something new never
# blocks a build; CI turns it on (DRUMDEM_WERROR=ON bash scripts/test.sh, the clang preset).
option(DRUMDEM_WERROR "Treat compiler warnings as errors (-Werror)" OFF)
if(DRUMDEM_WERROR)
  add_compile_options(-Werror)
endif()
# `omp simd` (physics/parallel.hpp) asks for vector lanes where they pay; clang reports every such
# loop it cannot vectorise (a rebuild's no-op update, a loop with a branch) as a warning, which
# -Werror would make an error. The release build is g++, whose throughput the benchmark measures.
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_compile_options(-Wno-pass-failed)
endif()
# -O3 without -ffast-math: results must be bit-reproducible and IEEE-faithful.
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

# Checked builds (scripts/sanitize.sh, scripts/fuzz.sh): AddressSanitizer and
# UndefinedBehaviorSanitizer, any undefined behaviour fatal; the fuzz build also instruments for
# libFuzzer's coverage (clang only). ThreadSanitizer (the tsan preset) cannot be combined with
# AddressSanitizer: the two runtimes each claim the address space for their shadow memory.
option(DRUMDEM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DRUMDEM_FUZZ "Build the libFuzzer targets in fuzz/ (clang; implies the sanitizers)" OFF)
option(DRUMDEM_TSAN "Build with ThreadSanitizer (not with DRUMDEM_SANITIZE or DRUMDEM_FUZZ)" OFF)
if(DRUMDEM_TSAN AND (DRUMDEM_SANITIZE OR DRUMDEM_FUZZ))
  message(FATAL_ERROR "DRUMDEM_TSAN cannot be combined with DRUMDEM_SANITIZE or DRUMDEM_FUZZ "
                      "(ThreadSanitizer and AddressSanitizer cannot share a process): turn one off, "
                      "or use a separate build directory (cmake --preset tsan, cmake --preset asan-ubsan)")
endif()
if(DRUMDEM_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
  add_compile_definitions(DRUMDEM_SANITIZED)  # tests skip their address-space limit (shadow memory)
endif()
if(DRUMDEM_SANITIZE OR DRUMDEM_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(DRUMDEM_SANITIZED)
endif()
if(DRUMDEM_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(SUNDIALS 6.4 REQUIRED COMPONENTS cvode arkode nvecserial)
find_package(GSL REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS unit_test_framework)
find_package(toml11 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
# Threads of the force kernel and the per-grain updates (physics/parallel.hpp): libgomp with g++,
# libomp (libomp-dev) with clang++.
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(benchmark QUIET)
# Optional: Open MPI for distributed studies (app/ and tests/ read MPI_CXX_FOUND).
set(MPI_CXX_SKIP_MPICXX ON)  # the C API from C++; not the deprecated C++ bindings
find_package(MPI COMPONENTS CXX QUIET)
find_program(GNUPLOT_EXECUTABLE gnuplot REQUIRED)

# The version string written into every run manifest (drumdem/version.hpp): `git describe` at
# every build, not at configure time, so that an incremental build after a commit names it
# (cmake/Version.cmake; the header is rewritten only when the string changes).
set(DRUMDEM_VERSION_HEADER ${CMAKE_BINARY_DIR}/generated/drumdem/version.hpp)
add_custom_target(drumdem_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DPROJECT_VERSION=${PROJECT_VERSION}
          -DOUTPUT=${DRUMDEM_VERSION_HEADER} -P ${CMAKE_SOURCE_DIR}/cmake/Version.cmake
  BYPRODUCTS ${DRUMDEM_VERSION_HEADER}
  COMMENT "version" VERBATIM)

# The engine's fingerprint (cmake/EngineFingerprint.cmake): the files that decide a run's frames,
# from the scene's text to the frame files and checkpoints, and the compiler with the flags that
# change code (-Werror does not). Everything else (the measurement in src/measure, the studies,
# verification, reports, the other commands) is left out: a study's finished runs stay valid
# across builds that change only those. Recomputed at every build; only a changed fingerprint
# recompiles what includes it.
file(GLOB_RECURSE DRUMDEM_ENGINE_SOURCES CONFIGURE_DEPENDS RELATIVE ${CMAKE_SOURCE_DIR}
  src/core/* src/physics/* src/scene/* src/io/* integrators/*.hpp integrators/*.cpp
  app/main.cpp app/run_*.hpp app/run_*.cpp app/resume.* app/scene_input.* app/point_process.*)
list(APPEND DRUMDEM_ENGINE_SOURCES CMakeLists.txt src/CMakeLists.txt integrators/CMakeLists.txt)
get_directory_property(engine_options COMPILE_OPTIONS)
list(REMOVE_ITEM engine_options -Werror)
string(REPLACE ";" " " engine_options "${engine_options}")
string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type)
# Besides the compiler, a run's bits depend on the C library (libm's log and exp in a scene's
# derived values, strtod under the scene reader), on the scene reader (toml11, which parses every
# number a scene gives), on Eigen (the stability limits a fault's diagnostic gives, in
# integrators/stability.cpp) and on the link options: a build that differs in one of them does
# not reuse another's finished runs. The C library's version is read when CMake configures, which
# scripts/build.sh and scripts/test.sh do at every build: a glibc upgrade is seen at the next one.
execute_process(COMMAND getconf GNU_LIBC_VERSION OUTPUT_VARIABLE engine_libc OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE libc_status)
if(NOT libc_status EQUAL 0 OR NOT engine_libc)
  set(engine_libc "libc unknown")
endif()
get_directory_property(engine_link_options LINK_OPTIONS)
string(REPLACE ";" " " engine_link_options "${engine_link_options}")
string(CONCAT engine_build "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} ${CMAKE_BUILD_TYPE} "
              "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${build_type}} ${engine_options}; link: ${CMAKE_EXE_LINKER_FLAGS} "
              "${CMAKE_EXE_LINKER_FLAGS_${build_type}} ${engine_link_options}; ${engine_libc}; toml11 ${toml11_VERSION}; "
              "Eigen ${Eigen3_VERSION}")
# generated/NAME_sources.txt lists the files (relative to the source tree); the target
# drumdem_NAME writes `output` with drumdem::NAME, the SHA-256 of their text and of engine_build,
# rewritten only when it changes: a header, or for an output ending in .cpp the definition that
# app/NAME.hpp declares (cmake/EngineFingerprint.cmake).
function(add_source_fingerprint name output)
  string(REPLACE "_fingerprint" "_sources.txt" list_file ${name})
  set(list_file ${CMAKE_BINARY_DIR}/generated/${list_file})
  string(REPLACE ";" "\n" listed "${ARGN}")
  file(CONFIGURE OUTPUT ${list_file} CONTENT "${listed}\n" @ONLY)
  list(TRANSFORM ARGN PREPEND ${CMAKE_SOURCE_DIR}/ OUTPUT_VARIABLE paths)
  add_custom_command(
    OUTPUT ${output}
    COMMAND ${CMAKE_COMMAND} -DNAME=${name} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DLIST_FILE=${list_file}
            "-DBUILD=${engine_build}" -DOUTPUT=${output} -P ${CMAKE_SOURCE_DIR}/cmake/EngineFingerprint.cmake
    DEPENDS ${paths} ${list_file} ${CMAKE_SOURCE_DIR}/cmake/EngineFingerprint.cmake
    COMMENT "${name}" VERBATIM)
  add_custom_target(drumdem_${name} DEPENDS ${output})
endfunction()
add_source_fingerprint(engine_fingerprint ${CMAKE_BINARY_DIR}/generated/drumdem/engine_fingerprint.hpp
                       ${DRUMDEM_ENGINE_SOURCES})

# The build's fingerprint: the same over every source of the drumdem binary (the engine, the
# measurement, the studies and their reports, the commands: their .hpp, .cpp and CMake files, so
# an editor's backup or a .rej changes nothing) and the same flags. A study point's
# measurement records it (measured_by), so a build that measures otherwise, committed or not,
# measures the finished runs again; the version string alone is the same for two dirty trees.
set(build_globs)
foreach(folder src integrators verification studies app)
  list(APPEND build_globs ${folder}/*.hpp ${folder}/*.cpp ${folder}/CMakeLists.txt)
endforeach()
file(GLOB_RECURSE DRUMDEM_BUILD_SOURCES CONFIGURE_DEPENDS RELATIVE ${CMAKE_SOURCE_DIR} ${build_globs})
# A source file, not a header (it changes with every edit): app/build_fingerprint.hpp declares it.
set(DRUMDEM_BUILD_FINGERPRINT_SOURCE ${CMAKE_BINARY_DIR}/generated/build_fingerprint.cpp)
add_source_fingerprint(build_fingerprint ${DRUMDEM_BUILD_FINGERPRINT_SOURCE} ${DRUMDEM_BUILD_SOURCES} CMakeLists.txt)

# One-way dependencies: src <- integrators <- verification, studies <- app, tests.
add_subdirectory(src)
add_subdirectory(integrators)
add_subdirectory(verification)
add_subdirectory(studies)
add_subdirectory(app)
if(benchmark_FOUND)
  add_subdirectory(bench)
endif()

if(DRUMDEM_FUZZ)
  add_subdirectory(fuzz)
endif()

enable_testing()
add_subdirectory(tests)
