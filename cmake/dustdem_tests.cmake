# Test helpers.
#
# dustdem_add_test(<name> LABEL <label> SOURCES <files...> LIBS <targets...>)
#   one googletest executable, registered with CTest under <label>; label `long` is only run
#   by `ctest -C long`.
# dustdem_add_mpi_test(<name> RANKS <k> LABEL <label> SOURCES ... LIBS ...)
#   the same executable run as `mpiexec -n k`. Open MPI refuses to run as root and to put
#   more ranks than cores without these settings, which containers and CI need.
include_guard(GLOBAL)

set(DUSTDEM_MPIEXEC_FLAGS --oversubscribe)
set(DUSTDEM_MPI_ENV OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
    OMPI_MCA_rmaps_base_oversubscribe=1)

function(dustdem_test_executable name)
    cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
    add_executable(${name} ${T_SOURCES})
    target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
    dustdem_target_options(${name})
endfunction()

function(dustdem_add_test name)
    cmake_parse_arguments(T "" "LABEL;TIMEOUT" "SOURCES;LIBS" ${ARGN})
    dustdem_test_executable(${name} SOURCES ${T_SOURCES} LIBS ${T_LIBS} GTest::gtest_main)
    if(T_LABEL STREQUAL "long")
        # Only `ctest -C long` runs these; a plain `ctest` leaves them out.
        add_test(NAME ${name} COMMAND ${name} CONFIGURATIONS long)
    else()
        add_test(NAME ${name} COMMAND ${name})
    endif()
    if(NOT T_TIMEOUT)
        set(T_TIMEOUT 300)
    endif()
    set_tests_properties(${name} PROPERTIES LABELS ${T_LABEL} TIMEOUT ${T_TIMEOUT})
endfunction()

function(dustdem_add_mpi_test name)
    cmake_parse_arguments(T "" "LABEL;RANKS;TIMEOUT;EXECUTABLE" "SOURCES;LIBS;ARGS" ${ARGN})
    if(T_SOURCES)
        dustdem_test_executable(${name}_exe SOURCES ${T_SOURCES} LIBS ${T_LIBS} MPI::MPI_CXX)
        set(T_EXECUTABLE ${name}_exe)
    endif()
    add_test(NAME ${name}
        COMMAND ${MPIEXEC_EXECUTABLE} ${DUSTDEM_MPIEXEC_FLAGS} ${MPIEXEC_NUMPROC_FLAG} ${T_RANKS}
                ${MPIEXEC_PREFLAGS} $<TARGET_FILE:${T_EXECUTABLE}> ${MPIEXEC_POSTFLAGS} ${T_ARGS})
    if(NOT T_TIMEOUT)
        set(T_TIMEOUT 300)
    endif()
    set_tests_properties(${name} PROPERTIES LABELS ${T_LABEL} TIMEOUT ${T_TIMEOUT}
        ENVIRONMENT "${DUSTDEM_MPI_ENV}" PROCESSORS ${T_RANKS})
endfunction()
