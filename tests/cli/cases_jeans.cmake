# `kinescape jeans`: values against formulas.md's tables, the physical form, JSON, and one case per bad input.
kinescape_cli_test(jeans_help EXIT 0 REGEX "Usage: kinescape jeans.*--lambda.*--S" ARGS jeans --help)
# formulas.md: (1+l)e^-l = 4.994e-4 at lambda = 10; F_MJ/F_J = 2.8468 at lambda = 6, S = 0.3.
kinescape_cli_test(jeans_lambda10 EXIT 0 REGEX "\\(1\\+lambda\\)e\\^-lambda +0.000499399\n" ARGS jeans --lambda 10)
kinescape_cli_test(jeans_modified EXIT 0 REGEX "F_MJ / F_J +2.8468[0-9]*\n" ARGS jeans --lambda 6 --S 0.3)
# The paper's N2 at the source of the lambda0 = 10 set-up with n = 1e15 m^-3: F_J = n sqrt(kT/(2 pi m)) 4.99399e-4.
kinescape_cli_test(jeans_physical EXIT 0
  REGEX "Jeans parameter lambda = GMm/\\(kTr\\) +10\n.*Jeans flux F_J +3.43299e\\+13 m\\^-2 s\\^-1\n +Jeans rate 4 pi r\\^2 F_J +4.31403e\\+26 s\\^-1\n"
  ARGS jeans --n 1e15 --t 100K --r 1000km --gm 2.9691376e11)
kinescape_cli_test(jeans_physical_modified EXIT 0 REGEX "Jeans parameter lambda = GMm/\\(kTr\\) +6\n.*speed ratio S = u/sqrt\\(2kT/m\\) +0.1\n +F_MJ / F_J +1.424"
  ARGS jeans --n 1e15 --t 100K --r 1666.6666667km --gm 2.9691376e11 --u 24.368576628m/s)
kinescape_cli_test(jeans_json EXIT 0 REGEX "^{\n  \"lambda\": 3.0,\n.*\n  \"modified_jeans_ratio\": 1.307[0-9]*\n}\n$"
  ARGS jeans --lambda 3 --S 0.1 --json)

# Bad inputs: exit 2, one line naming the value and what is accepted.
kinescape_cli_test(jeans_lambda_negative EXIT 2 REGEX "lambda = -1 is out of range \\(accepted: lambda >= 0, finite\\)"
  ONE_LINE ARGS jeans --lambda=-1)
kinescape_cli_test(jeans_S_nan EXIT 2 REGEX "S = nan is out of range \\(accepted: finite\\)" ONE_LINE
  ARGS jeans --lambda 3 --S nan)
kinescape_cli_test(jeans_t_zero EXIT 2 REGEX "t = 0 is out of range \\(accepted: t > 0, finite\\)" ONE_LINE
  ARGS jeans --n 1e15 --t 0 --r 1e6 --gm 1e11)
kinescape_cli_test(jeans_unknown_species EXIT 2 REGEX "unknown species 'Xe' \\(accepted: N2-paper," ONE_LINE
  ARGS jeans --n 1e15 --t 100 --r 1e6 --gm 1e11 --species Xe)
kinescape_cli_test(jeans_unknown_option EXIT 2 REGEX "unrecognised option '--frobnicate'" ONE_LINE
  ARGS jeans --lambda 3 --frobnicate)
kinescape_cli_test(jeans_mixed EXIT 2 REGEX "physical inputs .* and dimensionless inputs .* cannot be mixed" ONE_LINE
  ARGS jeans --lambda 3 --n 1e15)
kinescape_cli_test(jeans_no_inputs EXIT 2 REGEX "missing inputs: give --n, --t, --r" ONE_LINE ARGS jeans)
kinescape_cli_test(jeans_missing_gm EXIT 2 REGEX "missing required option --gm or --mass" ONE_LINE
  ARGS jeans --n 1e15 --t 100 --r 1e6)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/jeans_malformed.ini "lambda 3\n")
kinescape_cli_test(jeans_config_malformed EXIT 2 REGEX "jeans_malformed.ini.*invalid line 'lambda 3'" ONE_LINE
  ARGS jeans --config ${CMAKE_CURRENT_BINARY_DIR}/jeans_malformed.ini)
