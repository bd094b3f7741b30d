find_package(doctest 2.4 CONFIG REQUIRED)
include(doctest)

# doctest's main is compiled once and shared by every suite.
add_library(kinescape_doctest_main OBJECT doctest_main.cpp)
target_link_libraries(kinescape_doctest_main PUBLIC doctest::doctest)

# Every tests/<label>/*.cpp is one executable; its directory is its CTest label.
# A filter that selects no test case must fail, not pass silently.
foreach(label IN ITEMS unit validation slow)
  file(GLOB suite_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${label}/*.cpp)
  foreach(src IN LISTS suite_sources)
    get_filename_component(name ${src} NAME_WE)
    add_executable(${label}_${name} ${src} $<TARGET_OBJECTS:kinescape_doctest_main>)
    target_link_libraries(${label}_${name} PRIVATE kinescape::kinescape doctest::doctest kinescape_warnings)
    target_compile_definitions(${label}_${name} PRIVATE
      KINESCAPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      KINESCAPE_CLI="$<TARGET_FILE:kinescape_cli>")
    doctest_discover_tests(${label}_${name} TEST_PREFIX "${label}/${name}/"
      PROPERTIES LABELS ${label} FAIL_REGULAR_EXPRESSION "test cases: 0 [|]")
  endforeach()
endforeach()

# Command-line behaviour (exit codes, one-line errors) is tested on the real executable.
include(${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_tests.cmake)
