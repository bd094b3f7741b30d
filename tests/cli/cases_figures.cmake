# The figure pipeline end to end at the quick profile, as `make figN PROFILE=quick` runs it: the cases (cached in
# the build tree, so seconds after the first time), the plot and the checks; the driver exits non-zero when a
# claim checked at the quick profile fails. The figures share runs through the cache, so they run one after
# the other (each with two jobs): fig1 computes the sweep that fig2 - fig4 reuse.
set(previous_figure "")
foreach(fig fig1 fig2 fig3 fig4 fig5)
  add_test(NAME cli/${fig}_quick
           COMMAND env PROFILE=quick JOBS=2 KINESCAPE=$<TARGET_FILE:kinescape_cli>
                   CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/figures/cache OUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/figures/${fig}
                   ${PROJECT_SOURCE_DIR}/scripts/figure ${fig} all)
  set_tests_properties(cli/${fig}_quick PROPERTIES LABELS validation TIMEOUT 900 RESOURCE_LOCK figure_cache)
  if(previous_figure)
    set_tests_properties(cli/${fig}_quick PROPERTIES DEPENDS cli/${previous_figure}_quick)
  endif()
  set(previous_figure ${fig})
endforeach()
# `scripts/figure figN status` after the quick pipeline: every run of fig5 is in the cache; with an empty cache
# none is started.
add_test(NAME cli/fig5_quick_status
         COMMAND env PROFILE=quick KINESCAPE=$<TARGET_FILE:kinescape_cli> CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/figures/cache
                 ${PROJECT_SOURCE_DIR}/scripts/figure fig5 status)
set_tests_properties(cli/fig5_quick_status PROPERTIES LABELS validation DEPENDS cli/fig5_quick RESOURCE_LOCK figure_cache
                     PASS_REGULAR_EXPRESSION "case collisional: done \\(cache [0-9a-f]+, t = [0-9]+ R0/C0.*status: quick profile, 4 of 4 runs done")
add_test(NAME cli/fig5_status_empty_cache
         COMMAND env PROFILE=quick KINESCAPE=$<TARGET_FILE:kinescape_cli> CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/figures/no_cache
                 ${PROJECT_SOURCE_DIR}/scripts/figure fig5 status)
set_tests_properties(cli/fig5_status_empty_cache PROPERTIES LABELS unit
                     PASS_REGULAR_EXPRESSION "case collisional: not started.*status: quick profile, 0 of 4 runs done")

# `kinescape profile` and `kinescape check`: tables and verdicts, one-line errors (exit 2), failed claims (exit 1).
kinescape_cli_test(profile_collisionless_table EXIT 0 REGEX "# r_R0 n_n0 u_C0 T_T0 Tpar_T0 Tperp_T0 q_q0 flux_Phi00.1 0[.]99991"
                   ARGS profile --kind collisionless --lambda0 10 --points 2)
kinescape_cli_test(profile_kind_unknown EXIT 2 REGEX "--kind 'foo' is unknown \\(accepted: collisionless, fourier, isentropic\\)" ONE_LINE
                   ARGS profile --kind foo)
kinescape_cli_test(profile_r_min_below_source EXIT 2 REGEX "r-min = 0.5 is out of range \\(accepted: r-min >= 1, finite\\)"
                   ONE_LINE ARGS profile --kind collisionless --lambda0 10 --r-min 0.5)
kinescape_cli_test(profile_fourier_without_input EXIT 2 REGEX "give --run DIR or --table FILE \\(one of them\\)" ONE_LINE
                   ARGS profile --kind fourier)
kinescape_cli_test(check_claims_missing EXIT 2 REGEX "claims file 'no_such.ini' cannot be read" ONE_LINE
                   ARGS check --claims no_such.ini --data .)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/claims_incomplete.ini "[X.1]\nclaim = c\n")
kinescape_cli_test(check_claims_incomplete EXIT 2 REGEX "claims_incomplete.ini:1: claim X.1 has no 'rationale'" ONE_LINE
                   ARGS check --claims ${CMAKE_CURRENT_BINARY_DIR}/claims_incomplete.ini --data .)
kinescape_cli_test(check_without_runs_fails EXIT 1
                   REGEX "F5.b +- +expected > 3 \\(2 sigma\\)  NOT-RUN \\(no run output 'no_such_dir/collisional/run.json'.*[0-9]+ passed, 0 failed, .* not checked, [1-9][0-9]* not run"
                   ARGS check --claims ${PROJECT_SOURCE_DIR}/validation/claims/fig5.ini --data no_such_dir)
kinescape_cli_test(profile_isentropic_needs_run EXIT 2 REGEX "run" ONE_LINE ARGS profile --kind isentropic)
