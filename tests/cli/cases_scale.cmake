# `kinescape scale`: the paper's N2 set-up both ways, JSON, config files, and one case per bad input.
# Paper: N2 hard spheres (m = 4.65e-26 kg, sigma = 7.1e-19 m^2), T0 = 100 K, R0 = 1000 km; lambda0 = 10,
# Kn0 = 1e-3 need GM = lambda0 k T0 R0 / m = 2.9691376e11 m^3 s^-2 and n0 = 1/(sqrt(2) sigma Kn0 R0) = 9.95925e14 m^-3.
kinescape_cli_test(scale_help EXIT 0 REGEX "Usage: kinescape scale.*--lambda0.*--species" ARGS scale --help)
kinescape_cli_test(scale_forward_paper EXIT 0
  REGEX "lambda0 = GMm/\\(kT0 R0\\) +10\n +Kn0 = l0/R0 +0.001\n +Kn\\(R0\\) = l0/H0 = lambda0 Kn0 +0.01\n"
  ARGS scale --gm 2.9691376e11 --r0 1000km --t0 100K --n0 9.95925e14)
kinescape_cli_test(scale_reverse_paper EXIT 0
  REGEX "lambda0 = GMm/\\(kT0 R0\\) +10\n.*body mass M +4.44861e\\+21 kg\n.*source density n0 +9.95925e\\+14 m\\^-3\n"
  ARGS scale --lambda0 10 --kn0 1e-3)
# Pluto at solar-medium heating (published A.2: lambda0 ~ 10, Kn0 ~ 0.01), with unit suffixes.
kinescape_cli_test(scale_forward_pluto EXIT 0 REGEX "lambda0 = GMm/\\(kT0 R0\\) +9.80255\n +Kn0 = l0/R0 +0.00728015\n"
  ARGS scale --mass 1.303e22kg --r0 3600km --t0 83K --n0 3.8e7cm-3)
kinescape_cli_test(scale_json EXIT 0 REGEX "^{\n  \"species\": \"N2-paper\",\n.*\n  \"lambda0\": 10.0,\n.*\n}\n$"
  ARGS scale --lambda0 10 --kn0 1e-3 --json)

# Config files: the command line wins over the file.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/scale_reverse.ini "lambda0 = 3\nkn0 = 1e-3\nspecies = N2-paper\n")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/scale_malformed.ini "lambda0 = 3\nkn0 0.001\n")
kinescape_cli_test(scale_config EXIT 0 REGEX "lambda0 = GMm/\\(kT0 R0\\) +10\n +Kn0 = l0/R0 +0.001\n"
  ARGS scale --config ${CMAKE_CURRENT_BINARY_DIR}/scale_reverse.ini --lambda0 10)
kinescape_cli_test(scale_config_malformed EXIT 2 REGEX "scale_malformed.ini.*invalid line 'kn0 0.001'" ONE_LINE
  ARGS scale --config ${CMAKE_CURRENT_BINARY_DIR}/scale_malformed.ini)

# Bad inputs: exit 2, one line naming the value and what is accepted.
kinescape_cli_test(scale_t0_zero EXIT 2 REGEX "t0 = 0 is out of range \\(accepted: t0 > 0, finite\\)" ONE_LINE
  ARGS scale --lambda0 10 --kn0 1e-3 --t0 0K)
kinescape_cli_test(scale_t0_negative EXIT 2 REGEX "t0 = -5 is out of range \\(accepted: t0 > 0, finite\\)" ONE_LINE
  ARGS scale --gm 1e11 --r0 1e6 --t0=-5 --n0 1e15)
kinescape_cli_test(scale_lambda0_negative EXIT 2 REGEX "lambda0 = -1 is out of range \\(accepted: lambda0 >= 0, finite\\)"
  ONE_LINE ARGS scale --lambda0=-1 --kn0 1e-3)
kinescape_cli_test(scale_lambda0_infinite EXIT 2 REGEX "lambda0 = inf is out of range \\(accepted: lambda0 >= 0, finite\\)"
  ONE_LINE ARGS scale --lambda0 inf --kn0 1e-3)
kinescape_cli_test(scale_kn0_zero EXIT 2 REGEX "kn0 = 0 is out of range \\(accepted: kn0 > 0, finite\\)" ONE_LINE
  ARGS scale --lambda0 10 --kn0 0)
kinescape_cli_test(scale_unknown_species EXIT 2 REGEX "unknown species 'Xe' \\(accepted: N2-paper, N2,.*Ar, O, H\\)" ONE_LINE
  ARGS scale --lambda0 10 --kn0 1e-3 --species Xe)
kinescape_cli_test(scale_unknown_option EXIT 2 REGEX "unrecognised option '--frobnicate'" ONE_LINE
  ARGS scale --lambda0 10 --kn0 1e-3 --frobnicate 1)
kinescape_cli_test(scale_bad_suffix EXIT 2 REGEX "cannot read '1000miles' as a length \\(accepted: .*m, km, cm, R_earth\\)"
  ONE_LINE ARGS scale --lambda0 10 --kn0 1e-3 --r0 1000miles)
kinescape_cli_test(scale_mixed EXIT 2 REGEX "forward inputs .* and reverse inputs .* cannot be mixed" ONE_LINE
  ARGS scale --lambda0 10 --kn0 1e-3 --n0 1e15)
kinescape_cli_test(scale_no_inputs EXIT 2 REGEX "missing inputs: give --gm or --mass .* or --lambda0 with --kn0" ONE_LINE
  ARGS scale)
kinescape_cli_test(scale_missing_n0 EXIT 2 REGEX "missing required option --n0" ONE_LINE
  ARGS scale --gm 1e11 --r0 1e6 --t0 100)
kinescape_cli_test(scale_missing_kn0 EXIT 2 REGEX "missing required option --kn0" ONE_LINE ARGS scale --lambda0 10)
kinescape_cli_test(scale_gm_and_mass EXIT 2 REGEX "give --gm or --mass, not both" ONE_LINE
  ARGS scale --gm 1e11 --mass 1e21kg --r0 1e6 --t0 100 --n0 1e15)
kinescape_cli_test(scale_custom_gas_without_sigma EXIT 2 REGEX "--molecule-mass needs --sigma or --diameter" ONE_LINE
  ARGS scale --lambda0 10 --kn0 1e-3 --molecule-mass 28amu)
