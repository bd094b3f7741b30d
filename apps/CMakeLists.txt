file(GLOB kinescape_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(kinescape_cli ${kinescape_cli_sources})
set_target_properties(kinescape_cli PROPERTIES OUTPUT_NAME kinescape
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(kinescape_cli PRIVATE kinescape::kinescape Boost::program_options kinescape_warnings)
