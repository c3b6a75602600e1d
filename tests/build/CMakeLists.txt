# Build tier: what the build itself writes into the binary. Label `build`.
add_test(NAME build_info_names_the_commit_at_build_time
    COMMAND ${CMAKE_COMMAND}
            -DSCRIPT=${PROJECT_SOURCE_DIR}/cmake/dustdem_build_info.cmake
            -DTEMPLATE=${PROJECT_SOURCE_DIR}/campaign/build_info.hpp.in
            "-DGIT=${GIT_EXECUTABLE}"
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/build_info_work
            -P ${CMAKE_CURRENT_SOURCE_DIR}/build_info_test.cmake)
set_tests_properties(build_info_names_the_commit_at_build_time PROPERTIES LABELS build
    TIMEOUT 60 SKIP_REGULAR_EXPRESSION "SKIP: ")
