# `kinescape demo`: the tour runs, its collisionless DSMC run agrees with (1+lambda0)e^-lambda0, JSON works.
kinescape_cli_test(demo_help EXIT 0 REGEX "Usage: kinescape demo" ARGS demo --help)
# Table: the paper's set-up (M = 4.44861e21 kg for lambda0 = 10, Kn0 = 1e-3), and the DSMC escape rate at
# lambda0 = 2 within 3 of its standard errors of 3 e^-2 = 0.406006 (deviation printed as |x| < 3 sigma).
kinescape_cli_test(demo_tour EXIT 0
  REGEX "body mass M giving lambda0 = 10 +4.44861e\\+21 kg\n.*escape fraction Phi/Phi00 = \\(1\\+lambda0\\)e\\^-lambda0 +0.000499399\n.*A small collisionless DSMC run.*steady state reached +yes\n +Phi/Phi00 \\(DSMC\\) +0\\.[34][0-9]*\n.*\n +\\(1\\+lambda0\\)e\\^-lambda0 +0.406006\n +\\(DSMC - analytic\\) / error +-?([0-2](\\.[0-9]+)?|[0-9.]+e-[0-9]+) sigma\n"
  ARGS demo)
# JSON: one object, a key per section. (No "[" in these regexes: an unbalanced bracket stops CMake
# splitting the argument list, and ARGS would be swallowed into REGEX.)
kinescape_cli_test(demo_json EXIT 0
  REGEX "^{\n  \"scaling\": {\n.*\n  \"collisionless_escape\": {\n.*\n  \"jeans\": {\n.*\n  \"isentropic\": {\n.*\"profile\": .\n +{\n +\"r_R0\": 1.0,\n.*\n  \"chapman_enskog\": {\n.*\n  \"collisionless_profile\": {\n.*\n  \"dsmc\": {\n.*\"phi_analytic\": 0.406005[0-9]*,\n.*\n}\n$"
  ARGS demo --json)
kinescape_cli_test(demo_unknown_option EXIT 2 REGEX "unrecognised option '--frobnicate'" ONE_LINE ARGS demo --frobnicate)
