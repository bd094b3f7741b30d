# One concept per file: every .cpp under lib/kinescape belongs to the library.
file(GLOB_RECURSE kinescape_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/kinescape/*.cpp)
add_library(kinescape STATIC ${kinescape_sources})
add_library(kinescape::kinescape ALIAS kinescape)
target_include_directories(kinescape PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
target_link_libraries(kinescape PUBLIC Boost::headers Eigen3::Eigen nlohmann_json::nlohmann_json
                      Threads::Threads PRIVATE kinescape_warnings)
target_compile_features(kinescape PUBLIC cxx_std_20)
# sqrt as a single instruction (no errno branch) keeps the DSMC hot loops pipelined: -10% per step.
target_compile_options(kinescape PRIVATE -fno-math-errno)
