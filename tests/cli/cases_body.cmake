# `kinescape body` and `kinescape table`: the catalogue, interpolation in a synthetic table
# (tests/data/escape_table_synthetic.dat: ln(Phi/Phi00) = ln 0.8 - 0.6 lambda0 + 0.1 log10 Kn0, bilinear, so
# interpolation is exact and the printed rate can be checked against the formula), and one case per bad input.
set(body_catalogue ${PROJECT_SOURCE_DIR}/data/bodies/catalogue.ini)
set(body_table ${PROJECT_SOURCE_DIR}/tests/data/escape_table_synthetic.dat)
configure_file(${body_table} ${CMAKE_CURRENT_BINARY_DIR}/body_table/table.dat COPYONLY)

kinescape_cli_test(body_help EXIT 0 REGEX "Usage: kinescape body NAME.*--allow-extrapolation.*--species" ARGS body --help)
kinescape_cli_test(body_list EXIT 0
  REGEX "pluto-q0 +N2-paper +1450 +88 +4e\\+12 +22.95 +1.717e-07 +t0,n0\n +pluto-solar-medium +N2-paper +3600 +83 +3.8e\\+07 +9.803 +0.00728 +-\n"
  ARGS body --list --catalogue ${body_catalogue})
kinescape_cli_test(body_list_json EXIT 0 REGEX "\"name\": \"comet-like\",\n +\"species\": \"CO2\""
  ARGS body --list --json --catalogue ${body_catalogue})
# The default catalogue is the executable's ../../data: only where the build directory sits in the source tree.
get_filename_component(body_build_parent ${PROJECT_BINARY_DIR} DIRECTORY)
if(body_build_parent STREQUAL PROJECT_SOURCE_DIR)
  kinescape_cli_test(body_list_default_catalogue EXIT 0 REGEX "data/bodies/catalogue.ini\n.*titan-n2" ARGS body --list)
endif()

# Pluto at solar-medium heating: lambda0 = 9.80255, Kn0 = 0.00728015, so the synthetic table gives
# Phi/Phi00 = 0.8 exp(-0.6 * 9.80255) 0.00728015^0.1 = 0.00180271, and Phi/Phi_J = 1.5 (lambda0 > 2).
kinescape_cli_test(body_table_value EXIT 0
  REGEX "lambda0 = GMm/\\(kT0 R0\\) +9.80255\n +Kn0 = l0/R0 +0.00728015\n.*regime +Jeans-like\n.*source of the rate +table-interpolation\n +Phi/Phi00 +0.00180271\n.*Phi / Phi_Jeans +1.5\n"
  ARGS body pluto-solar-medium --catalogue ${body_catalogue} --table ${body_table})
kinescape_cli_test(body_json_keys EXIT 0
  REGEX "\n  \"lambda0\": 9.80255[0-9]*,\n  \"kn0\": 0.00728015[0-9]*,.*\n  \"regime\": \"Jeans-like\",.*\n  \"source\": \"table-interpolation\",\n  \"phi_over_phi00\": 0.0018027[0-9]*,.*\n  \"phi_per_s\": [0-9.e+]+,\n  \"phi_per_s_err\": [0-9.e+]+,\n  \"mass_loss_amu_per_s\": [0-9.e+]+,.*\n  \"phi_jeans_per_s\": [0-9.e+]+,"
  ARGS body pluto-solar-medium --json --catalogue ${body_catalogue} --table ${body_table})
# A Jeans-like rate from a table names the particle-number bias measured in session 19 (not in its error bar).
kinescape_cli_test(body_jeans_like_bias_note EXIT 0
  REGEX "regime +Jeans-like\n.*known bias: DSMC at the default 30 molecules per n0-cell"
  ARGS body pluto-solar-medium --catalogue ${body_catalogue} --table ${body_table})
kinescape_cli_test(body_jeans_like_bias_json EXIT 0 REGEX "\"particle_number_bias\": \"DSMC at the default 30"
  ARGS body pluto-solar-medium --json --catalogue ${body_catalogue} --table ${body_table})
# A described body: the same numbers from the command line, with unit suffixes.
kinescape_cli_test(body_described EXIT 0 REGEX "Phi/Phi00 +0.00180271\n"
  ARGS body --mass 1.303e22kg --radius 1188.3km --r0 3600km --t0 83K --n0 3.8e7cm-3 --species N2-paper --table ${body_table})
# --run: a fresh DSMC run instead of the table (lambda0 ~ 0, Kn0 = 1: a fraction of a second). Near free
# evaporation Phi/Phi00 is close to 1.
kinescape_cli_test(body_run EXIT 0 REGEX "source of the rate +dsmc-run\n +Phi/Phi00 +(0.9|1.0)"
  ARGS body --gm 1 --radius 1km --r0 1km --t0 100K --n0 9.96e14 --species N2-paper --run --target-error 0.05
       --out ${CMAKE_CURRENT_BINARY_DIR}/body_run --table ${body_table})
kinescape_cli_test(body_run_bad_r1 EXIT 2 REGEX "r1 = 0.5 is out of range \\(accepted: r1 > 1, or 0 for the default\\)" ONE_LINE
  ARGS body pluto-solar-medium --run --r1 0.5 --out ${CMAKE_CURRENT_BINARY_DIR}/body_run_bad --catalogue ${body_catalogue})
# Beyond the table only when asked, and labelled.
kinescape_cli_test(body_beyond_table EXIT 2
  REGEX "lambda0 = 22.95 is beyond the escape table .* \\(accepted: 0 <= lambda0 <= 15\\). give --allow-extrapolation for the labelled Jeans extrapolation, or --run"
  ONE_LINE ARGS body pluto-q0 --catalogue ${body_catalogue} --table ${body_table})
kinescape_cli_test(body_jeans_extrapolation EXIT 0
  REGEX "source of the rate +jeans-extrapolation\n.*WARNING: lambda0 = 22.95 is beyond the table \\(largest lambda0 15\\): Jeans EXTRAPOLATION"
  ARGS body pluto-q0 --allow-extrapolation --catalogue ${body_catalogue} --table ${body_table})
# Kn0 below the table (n0 100 times Pluto's): no extrapolation in Kn0, even when extrapolation is allowed.
kinescape_cli_test(body_kn0_outside EXIT 2
  REGEX "kn0 = 7.28e-05 is outside the escape table .* \\(accepted: 0.001 <= kn0 <= 1\\). give --run for a fresh DSMC run"
  ONE_LINE ARGS body --gm 8.6966e11 --radius 1188km --r0 3600km --t0 83K --n0 3.8e9cm-3 --species N2-paper --table ${body_table})
kinescape_cli_test(body_kn0_outside_allowed EXIT 2 REGEX "extrapolates only beyond the largest lambda0" ONE_LINE
  ARGS body --gm 8.6966e11 --radius 1188km --r0 3600km --t0 83K --n0 3.8e9cm-3 --species N2-paper --allow-extrapolation
       --table ${body_table})

# Bad input: exit 2, one line saying what is wrong or missing.
kinescape_cli_test(body_unknown EXIT 2
  REGEX "unknown body 'vulcan' \\(accepted: pluto-q0, pluto-solar-medium, early-earth-o, titan-n2, comet-like\\)" ONE_LINE
  ARGS body vulcan --catalogue ${body_catalogue} --table ${body_table})
kinescape_cli_test(body_bad_unit EXIT 2 REGEX "cannot read '3600miles' as a length \\(accepted: .*m, km, cm, R_earth\\)" ONE_LINE
  ARGS body --gm 8.7e11 --radius 1188km --r0 3600miles --t0 83K --n0 3.8e7cm-3 --species N2-paper --table ${body_table})
kinescape_cli_test(body_missing_fields EXIT 2
  REGEX "missing --t0, --species \\(a described body needs --gm or --mass, --radius, --r0, --t0, --n0 and --species" ONE_LINE
  ARGS body --gm 8.7e11 --radius 1188km --r0 3600km --n0 3.8e7cm-3 --table ${body_table})
kinescape_cli_test(body_missing_mass EXIT 2 REGEX "missing --gm or --mass \\(a described body" ONE_LINE
  ARGS body --radius 1188km --r0 3600km --t0 83K --n0 3.8e7cm-3 --species N2 --table ${body_table})
kinescape_cli_test(body_negative_t0 EXIT 2 REGEX "t0 = -5 is out of range \\(accepted: t0 > 0, finite\\)" ONE_LINE
  ARGS body --gm 8.7e11 --radius 1188km --r0 3600km --t0=-5K --n0 3.8e7cm-3 --species N2-paper --table ${body_table})
kinescape_cli_test(body_r0_below_surface EXIT 2 REGEX "r0 = .* m is below the body's radius .* \\(accepted: r0 >= radius\\)"
  ONE_LINE ARGS body --gm 8.7e11 --radius 1188km --r0 1000km --t0 83K --n0 3.8e7cm-3 --species N2-paper --table ${body_table})
kinescape_cli_test(body_unknown_species EXIT 2 REGEX "unknown species 'Xe' \\(accepted: N2-paper, N2," ONE_LINE
  ARGS body --gm 8.7e11 --radius 1188km --r0 3600km --t0 83K --n0 3.8e7cm-3 --species Xe --table ${body_table})
kinescape_cli_test(body_name_and_fields EXIT 2 REGEX "a catalogue body \\(pluto-q0\\) takes no --gm/--mass" ONE_LINE
  ARGS body pluto-q0 --t0 90K --catalogue ${body_catalogue} --table ${body_table})
kinescape_cli_test(body_nothing EXIT 2 REGEX "missing body: give a catalogue NAME \\(see --list\\)" ONE_LINE ARGS body)
kinescape_cli_test(body_table_missing EXIT 2 REGEX "escape table 'no_such_table.dat' cannot be read" ONE_LINE
  ARGS body pluto-q0 --catalogue ${body_catalogue} --table no_such_table.dat)
kinescape_cli_test(body_catalogue_missing EXIT 2 REGEX "catalogue 'no_such.ini' cannot be read" ONE_LINE
  ARGS body --list --catalogue no_such.ini)

kinescape_cli_test(table_help EXIT 0 REGEX "Usage: kinescape table build --lambda0 L1,L2,.*table add RUN_DIR.*table show"
  ARGS table --help)
kinescape_cli_test(table_show EXIT 0
  REGEX "20 points. interpolation grid 5 lambda0 x 4 Kn0 \\(0 <= lambda0 <= 15, 0.001 <= Kn0 <= 1\\)\n.*\n +15 +1 +9.8728e-05 +0.02 "
  ARGS table show --dir ${CMAKE_CURRENT_BINARY_DIR}/body_table)
# (No ';' and no '[' in these regexes: ';' splits a CMake list, an unbalanced '[' stops the splitting.)
kinescape_cli_test(table_show_json EXIT 0 REGEX "\"grid\": {\n +\"lambda0\": .\n +0.0,.*\"phi_over_phi00\": 0.59265458,"
  ARGS table show --json --dir ${CMAKE_CURRENT_BINARY_DIR}/body_table)
kinescape_cli_test(table_no_action EXIT 2 REGEX "missing action \\(accepted: build, add, show\\)" ONE_LINE ARGS table)
kinescape_cli_test(table_unknown_action EXIT 2 REGEX "unknown table action 'plot' \\(accepted: build, add, show\\)" ONE_LINE
  ARGS table plot)
kinescape_cli_test(table_build_bad_list EXIT 2 REGEX "--lambda0 '0,x': 'x' is not a number" ONE_LINE
  ARGS table build --lambda0 0,x --kn0 1 --dir unused)
kinescape_cli_test(table_build_bad_kn0 EXIT 2 REGEX "kn0 = 0 is out of range \\(accepted: kn0 > 0, finite\\)" ONE_LINE
  ARGS table build --lambda0 0 --kn0 1,0 --dir unused)
kinescape_cli_test(table_build_missing_dir EXIT 2 REGEX "missing required option --dir" ONE_LINE
  ARGS table build --lambda0 0 --kn0 1)
kinescape_cli_test(table_add_no_runs EXIT 2 REGEX "missing run directories" ONE_LINE ARGS table add --dir unused)
kinescape_cli_test(table_add_unreadable EXIT 2 REGEX "'no_such_run/run.json' cannot be read" ONE_LINE
  ARGS table add no_such_run --dir unused)
kinescape_cli_test(table_show_missing EXIT 2 REGEX "escape table '.*no_such_dir/table.dat' cannot be read" ONE_LINE
  ARGS table show --dir no_such_dir)

# A tiny real build (a near-collisionless point, well under a second), then the same command reuses it.
set(body_tiny ${CMAKE_CURRENT_BINARY_DIR}/body_tiny_table)
add_test(NAME cli/table_build_clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${body_tiny})
kinescape_cli_test(table_build_tiny EXIT 0 REGEX "\\[1/1\\] lambda0 = 0, Kn0 = 1: computed in .*table.dat: 1 points\n"
  ARGS table build --lambda0 0 --kn0 1 --r1 2 --target-error 0.05 --dir ${body_tiny})
kinescape_cli_test(table_build_reuse EXIT 0 REGEX "\\[1/1\\] lambda0 = 0, Kn0 = 1: reused"
  ARGS table build --lambda0 0 --kn0 1 --r1 2 --target-error 0.05 --threads 2 --dir ${body_tiny})
kinescape_cli_test(table_build_show EXIT 0 REGEX "1 points. interpolation grid 1 lambda0 x 1 Kn0"
  ARGS table show --dir ${body_tiny})
set_tests_properties(cli/table_build_clean PROPERTIES FIXTURES_SETUP body_tiny_clean LABELS unit)
set_tests_properties(cli/table_build_tiny PROPERTIES FIXTURES_REQUIRED body_tiny_clean FIXTURES_SETUP body_tiny_built)
set_tests_properties(cli/table_build_reuse cli/table_build_show PROPERTIES FIXTURES_REQUIRED body_tiny_built)
# A run with a known bias (tests/data/run_early_sampled: lambda0 = 10, Kn0 = 0.1, --min-transient 5, made by
# `kinescape run --lambda0 10 --kn0 0.1 --r1 3 --min-transient 5 --target-error 0.3`): refused, or left out
# with --skip-biased; nothing is written either way.
set(early_sampled_run ${PROJECT_SOURCE_DIR}/tests/data/run_early_sampled)
kinescape_cli_test(table_add_refuses_known_bias EXIT 2
  REGEX "run_early_sampled: known bias \\(min-transient = 5 R0/C0 is below 400 for a collisional gas" ONE_LINE
  ARGS table add ${early_sampled_run} --dir ${CMAKE_CURRENT_BINARY_DIR}/table_add_biased)
kinescape_cli_test(table_add_skip_biased EXIT 2
  REGEX "left out .*run_early_sampled: known bias \\(min-transient = 5.*no run left to add: every one has a known bias"
  ARGS table add ${early_sampled_run} --dir ${CMAKE_CURRENT_BINARY_DIR}/table_add_biased --skip-biased)
