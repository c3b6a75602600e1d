# The commit a build reports is the sources' at build time (cmake/dustdem_build_info.cmake).
# In a scratch git repository: the header names the commit it was run at, a later commit
# without a new configure is named at the next run, a run with nothing changed leaves the
# header untouched (nothing recompiles), an uncommitted change is reported as -dirty, a
# commit given with -DDUSTDEM_GIT_COMMIT wins, and a tree without .git says "unknown".
#
#   cmake -DSCRIPT=cmake/dustdem_build_info.cmake -DTEMPLATE=campaign/build_info.hpp.in
#         -DGIT=/usr/bin/git -DWORK=<scratch folder> -P build_info_test.cmake
cmake_minimum_required(VERSION 3.20)

if("${GIT}" STREQUAL "" OR NOT EXISTS "${GIT}")
    message("SKIP: no git executable")
    return()
endif()

file(REMOVE_RECURSE "${WORK}")
set(repo "${WORK}/repo")
set(header "${WORK}/out/build_info.hpp")
file(MAKE_DIRECTORY "${repo}")

function(git)
    execute_process(COMMAND "${GIT}" ${ARGN} WORKING_DIRECTORY "${repo}"
        OUTPUT_VARIABLE out OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_VARIABLE err
        RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
        message(FATAL_ERROR "git ${ARGN} failed: ${err}")
    endif()
    set(git_out "${out}" PARENT_SCOPE)
endfunction()

function(commit_file text)
    file(WRITE "${repo}/file.txt" "${text}\n")
    git(add file.txt)
    git(-c user.name=test -c user.email=test@example.invalid commit -q -m "${text}")
    git(rev-parse --short HEAD)
    set(head "${git_out}" PARENT_SCOPE)
endfunction()

# Runs the script as the build does; `source_dir` and `commit` as the build passes them.
function(write_header source_dir commit)
    execute_process(COMMAND "${CMAKE_COMMAND}" -DTEMPLATE=${TEMPLATE} -DOUTPUT=${header}
        -DSOURCE_DIR=${source_dir} -DGIT=${GIT} -DCOMMIT=${commit} -DPROJECT_VERSION=9.8.7
        -DCMAKE_BUILD_TYPE=Release -P "${SCRIPT}"
        RESULT_VARIABLE rc ERROR_VARIABLE err)
    if(NOT rc EQUAL 0)
        message(FATAL_ERROR "dustdem_build_info.cmake failed: ${err}")
    endif()
endfunction()

function(expect_commit expected what)
    file(STRINGS "${header}" line REGEX "git_commit")
    if(NOT line MATCHES "git_commit = \"([^\"]*)\"")
        message(FATAL_ERROR "${what}: no git_commit line in ${header}")
    endif()
    if(NOT CMAKE_MATCH_1 STREQUAL expected)
        message(FATAL_ERROR "${what}: header names '${CMAKE_MATCH_1}', expected '${expected}'")
    endif()
endfunction()

git(init -q)
commit_file("first")
set(first "${head}")
write_header("${repo}" "")
expect_commit("${first}" "first build")
file(STRINGS "${header}" version_line REGEX "version = ")
if(NOT version_line MATCHES "\"9.8.7\"")
    message(FATAL_ERROR "the header does not carry PROJECT_VERSION: ${version_line}")
endif()

# A commit after the configure: the next build must name it (it named the first for ever).
commit_file("second")
set(second "${head}")
if(second STREQUAL first)
    message(FATAL_ERROR "the scratch repository did not advance")
endif()
write_header("${repo}" "")
expect_commit("${second}" "build after a new commit")

# Nothing changed: the header keeps its time stamp, so nothing that includes it recompiles.
file(TIMESTAMP "${header}" before "%s")
execute_process(COMMAND "${CMAKE_COMMAND}" -E sleep 1.1)
write_header("${repo}" "")
file(TIMESTAMP "${header}" after "%s")
if(NOT before STREQUAL after)
    message(FATAL_ERROR "an unchanged commit rewrote the header (${before} -> ${after})")
endif()

# An uncommitted change is part of what was built.
file(APPEND "${repo}/file.txt" "edited\n")
write_header("${repo}" "")
expect_commit("${second}-dirty" "build of an edited tree")

# A commit given at configure wins (container builds pass the host's).
write_header("${repo}" "given-abc123")
expect_commit("given-abc123" "build with -DDUSTDEM_GIT_COMMIT")

# A source tree without .git, and no commit given.
file(MAKE_DIRECTORY "${WORK}/archive")
write_header("${WORK}/archive" "")
expect_commit("unknown" "build of an archive")

file(REMOVE_RECURSE "${WORK}")
message(STATUS "build_info: all cases pass")
