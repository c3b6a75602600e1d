# dustdem::campaign: the sweep. Configs, the task grid and scheduler, the MPI master/worker
# farm over the campaign store, and reduce. Uses io/ for every file format.

# build_info.hpp (version, commit, build type) is written at every build, not only at
# configure: the commit must be the sources' when the binary was built, since it is stored in
# every campaign file and compared on resume. The script rewrites the header only when its
# text changes, so an unchanged commit recompiles nothing.
set(DUSTDEM_BUILD_INFO_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/campaign/build_info.hpp)
set(DUSTDEM_BUILD_INFO_ARGS
    -DTEMPLATE=${CMAKE_CURRENT_SOURCE_DIR}/build_info.hpp.in
    -DOUTPUT=${DUSTDEM_BUILD_INFO_HEADER}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    "-DGIT=${GIT_EXECUTABLE}"
    "-DCOMMIT=${DUSTDEM_GIT_COMMIT_GIVEN}"
    -DPROJECT_VERSION=${PROJECT_VERSION}
    "-DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}"
    -P ${PROJECT_SOURCE_DIR}/cmake/dustdem_build_info.cmake)
# Once now, so the header exists for the first build and for tools that read the sources.
execute_process(COMMAND ${CMAKE_COMMAND} ${DUSTDEM_BUILD_INFO_ARGS} COMMAND_ERROR_IS_FATAL ANY)
add_custom_target(dustdem_build_info
    COMMAND ${CMAKE_COMMAND} ${DUSTDEM_BUILD_INFO_ARGS}
    BYPRODUCTS ${DUSTDEM_BUILD_INFO_HEADER}
    COMMENT "Commit of the sources for --version and the campaign files"
    VERBATIM)

file(GLOB_RECURSE DUSTDEM_CAMPAIGN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(dustdem_campaign STATIC ${DUSTDEM_CAMPAIGN_SOURCES})
add_library(dustdem::campaign ALIAS dustdem_campaign)
add_dependencies(dustdem_campaign dustdem_build_info)
target_include_directories(dustdem_campaign PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
    $<INSTALL_INTERFACE:${DUSTDEM_INSTALL_INCLUDEDIR}>)
target_link_libraries(dustdem_campaign PUBLIC dustdem::io dustdem::engine dustdem::analysis
    MPI::MPI_CXX MPI::MPI_C)
dustdem_target_options(dustdem_campaign)
