# Test tiers (style.md §12). Every tests/<tier>/**/test_*.cpp is one googletest executable
# with the CTest label of its tier. `long` tests only run with `ctest -C long`, so a plain
# `ctest` excludes them. MPI tests are declared in tests/mpi/CMakeLists.txt.
include(dustdem_tests)

add_library(dustdem_test_support INTERFACE)
target_include_directories(dustdem_test_support INTERFACE ${PROJECT_SOURCE_DIR})

function(dustdem_add_tier tier glob_root libs)
    file(GLOB_RECURSE files CONFIGURE_DEPENDS ${glob_root}/test_*.cpp)
    if(NOT tier STREQUAL "long")
        list(FILTER files EXCLUDE REGEX "/long/")
    endif()
    foreach(file ${files})
        get_filename_component(stem ${file} NAME_WE)
        file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${file})
        string(REGEX REPLACE "[/.]" "_" target ${rel})
        string(REGEX REPLACE "_cpp$" "" target ${target})
        dustdem_add_test(${target} LABEL ${tier} SOURCES ${file} LIBS ${libs} dustdem_test_support)
        if(tier STREQUAL "long")
            set_tests_properties(${target} PROPERTIES TIMEOUT 7200)
        endif()
    endforeach()
endfunction()

dustdem_add_tier(unit ${CMAKE_CURRENT_SOURCE_DIR}/unit/engine dustdem::engine)
dustdem_add_tier(unit ${CMAKE_CURRENT_SOURCE_DIR}/unit/analysis dustdem::analysis)
dustdem_add_tier(unit ${CMAKE_CURRENT_SOURCE_DIR}/unit/io dustdem::io)
dustdem_add_tier(unit ${CMAKE_CURRENT_SOURCE_DIR}/unit/campaign dustdem::campaign)
dustdem_add_tier(physics ${CMAKE_CURRENT_SOURCE_DIR}/physics dustdem::engine)
dustdem_add_tier(regression ${CMAKE_CURRENT_SOURCE_DIR}/regression dustdem::engine)
dustdem_add_tier(long ${CMAKE_CURRENT_SOURCE_DIR}/physics/long dustdem::engine)

# Tiers with their own CMakeLists: mpi (ranks), cli (runs the dustdem executable),
# reduce (reducer and plots end to end), docs (the config JSON Schema), python (the reader),
# install (cmake --install and a consumer project), faults (fault injection), jobs (the
# scripts of jobs/ that are not campaigns), build (what the build writes into the binary).
foreach(dir mpi cli reduce docs python install faults jobs build)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
        add_subdirectory(${dir})
    endif()
endforeach()
