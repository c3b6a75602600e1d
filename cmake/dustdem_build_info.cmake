# Writes campaign/build_info.hpp at build time, so the commit a binary reports (`--version`,
# and the code_version stored in every campaign file and compared on resume) is the one its
# sources were at when it was built, not when the build folder was configured: after
# `git pull && cmake --build build` the binary names the new commit.
#
# Run with `cmake -P` and these variables:
#   TEMPLATE     campaign/build_info.hpp.in
#   OUTPUT       the header to write; rewritten only when its text changes, so an unchanged
#                commit recompiles nothing
#   SOURCE_DIR   the source tree (asked with `git describe` if it has .git)
#   GIT          the git executable ("" if none was found)
#   COMMIT       a commit given with -DDUSTDEM_GIT_COMMIT=... ("" if none): it wins, for
#                source trees without .git (an archive, a container build)
#   PROJECT_VERSION, CMAKE_BUILD_TYPE   as the configure step had them
cmake_minimum_required(VERSION 3.20)

foreach(var TEMPLATE OUTPUT SOURCE_DIR PROJECT_VERSION)
    if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
        message(FATAL_ERROR "dustdem_build_info.cmake: ${var} is not set")
    endif()
endforeach()

set(DUSTDEM_GIT_COMMIT "unknown")
if(NOT "${COMMIT}" STREQUAL "")
    set(DUSTDEM_GIT_COMMIT "${COMMIT}")
elseif(NOT "${GIT}" STREQUAL "" AND EXISTS "${SOURCE_DIR}/.git")
    execute_process(COMMAND "${GIT}" describe --always --dirty --tags
        WORKING_DIRECTORY "${SOURCE_DIR}"
        OUTPUT_VARIABLE described OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET
        RESULT_VARIABLE git_result)
    if(git_result EQUAL 0 AND NOT "${described}" STREQUAL "")
        set(DUSTDEM_GIT_COMMIT "${described}")
    endif()
endif()

# configure_file leaves OUTPUT (and its time stamp) alone when the text is the same.
configure_file("${TEMPLATE}" "${OUTPUT}" @ONLY)
