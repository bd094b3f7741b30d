# kinescape_cli_test(<name> EXIT <rc> REGEX <regex> [ONE_LINE] ARGS <arg>...)
function(kinescape_cli_test name)
  cmake_parse_arguments(T "ONE_LINE" "EXIT;REGEX" "ARGS" ${ARGN})
  string(REPLACE ";" "\\;" args "${T_ARGS}")
  add_test(NAME cli/${name}
    COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:kinescape_cli> "-DARGS=${args}"
            -DEXPECT_RC=${T_EXIT} "-DEXPECT_REGEX=${T_REGEX}" -DEXPECT_LINES=${T_ONE_LINE}
            -P ${CMAKE_CURRENT_LIST_DIR}/run_cli.cmake
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(cli/${name} PROPERTIES LABELS unit)
endfunction()

# Each subcommand's cases live in their own file beside this one.
file(GLOB cli_case_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/cases_*.cmake)
foreach(f IN LISTS cli_case_files)
  include(${f})
endforeach()

# Checkpoint and --resume: byte-identical outputs.
add_test(NAME cli/resume_is_byte_identical
         COMMAND ${CMAKE_CURRENT_LIST_DIR}/resume_identical.sh $<TARGET_FILE:kinescape_cli>
                 ${CMAKE_CURRENT_BINARY_DIR}/resume_identical)
set_tests_properties(cli/resume_is_byte_identical PROPERTIES LABELS validation)
# Killed outright three times (only the periodic checkpoints survive) and resumed: the same bytes.
add_test(NAME cli/crash_resume_loop_is_byte_identical
         COMMAND ${CMAKE_CURRENT_LIST_DIR}/crash_resume_loop.sh $<TARGET_FILE:kinescape_cli>
                 ${CMAKE_CURRENT_BINARY_DIR}/crash_resume_loop)
set_tests_properties(cli/crash_resume_loop_is_byte_identical PROPERTIES LABELS validation)

# kinescape table build: a point interrupted mid-run resumes from its checkpoint, the same bytes.
add_test(NAME cli/table_build_resumes_a_point
         COMMAND ${CMAKE_CURRENT_LIST_DIR}/table_resume.sh $<TARGET_FILE:kinescape_cli>
                 ${CMAKE_CURRENT_BINARY_DIR}/table_resume)
set_tests_properties(cli/table_build_resumes_a_point PROPERTIES LABELS validation)

# kinescape sweep: the replica merge, reuse, and (with MPI) 2 ranks = serial, byte for byte.
add_test(NAME cli/sweep_merges_replicas
         COMMAND ${CMAKE_CURRENT_LIST_DIR}/sweep_merge.sh $<TARGET_FILE:kinescape_cli>
                 ${CMAKE_CURRENT_LIST_DIR}/data/sweep_profile.ini ${CMAKE_CURRENT_BINARY_DIR}/sweep_merge)
set_tests_properties(cli/sweep_merges_replicas PROPERTIES LABELS validation)

# Escape probes: the gas unchanged by them, and a run interrupted while probing resumes to the same bytes.
add_test(NAME cli/probes_leave_the_gas_and_resume_identically
         COMMAND ${CMAKE_CURRENT_LIST_DIR}/probes_resume.sh $<TARGET_FILE:kinescape_cli>
                 ${CMAKE_CURRENT_BINARY_DIR}/probes_resume)
set_tests_properties(cli/probes_leave_the_gas_and_resume_identically PROPERTIES LABELS validation)
add_test(NAME cli/weight_zones_resume_identically
         COMMAND ${CMAKE_CURRENT_LIST_DIR}/zones_resume.sh $<TARGET_FILE:kinescape_cli>
                 ${CMAKE_CURRENT_BINARY_DIR}/zones_resume)
set_tests_properties(cli/weight_zones_resume_identically PROPERTIES LABELS validation)

# `make paper` keeps a generated block whose outputs are missing instead of wiping it.
add_test(NAME cli/paper_keeps_blocks_without_outputs
         COMMAND ${CMAKE_CURRENT_LIST_DIR}/paper_keeps_blocks.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/paper_keeps_blocks)
set_tests_properties(cli/paper_keeps_blocks_without_outputs PROPERTIES LABELS unit)
