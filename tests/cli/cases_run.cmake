# `kinescape run`: each bad input is a one-line error naming the value and what is accepted, exit 2,
# before any simulation starts.
kinescape_cli_test(run_help EXIT 0 REGEX "Usage: kinescape run --lambda0 L --kn0 K.*--particles-per-cell" ARGS run --help)
kinescape_cli_test(run_lambda0_negative EXIT 2 REGEX "lambda0 = -1 is out of range \\(accepted: lambda0 >= 0, finite\\)"
  ONE_LINE ARGS run --lambda0=-1 --kn0 1e-3)
kinescape_cli_test(run_lambda0_nan EXIT 2 REGEX "lambda0 = nan is out of range \\(accepted: lambda0 >= 0, finite\\)"
  ONE_LINE ARGS run --lambda0 nan --kn0 1e-3)
kinescape_cli_test(run_kn0_zero EXIT 2 REGEX "kn0 = 0 is out of range \\(accepted: kn0 > 0, finite\\)" ONE_LINE
  ARGS run --lambda0 2 --kn0 0)
kinescape_cli_test(run_r1_one EXIT 2 REGEX "r1 = 1 is out of range \\(accepted: r1 > 1, or 0 for the default\\)" ONE_LINE
  ARGS run --lambda0 2 --kn0 1e-3 --r1 1)
kinescape_cli_test(run_r1_below_r0 EXIT 2 REGEX "r1 = 0.5 is out of range \\(accepted: r1 > 1, or 0 for the default\\)" ONE_LINE
  ARGS run --lambda0 2 --kn0 1e-3 --r1 0.5)
kinescape_cli_test(run_particles_per_cell_zero EXIT 2
  REGEX "particles-per-cell = 0 is out of range \\(accepted: particles-per-cell >= 1, finite\\)" ONE_LINE
  ARGS run --lambda0 2 --kn0 1e-3 --particles-per-cell 0)
kinescape_cli_test(run_step_factor_zero EXIT 2 REGEX "step-factor = 0 is out of range \\(accepted: 0 < step-factor <= 2\\)"
  ONE_LINE ARGS run --lambda0 2 --kn0 1e-3 --step-factor 0)
kinescape_cli_test(run_vdf_radius_outside EXIT 2 REGEX "vdf-radius = 50 is out of range \\(accepted: 1 <= vdf-radius < 40\\)"
  ONE_LINE ARGS run --lambda0 2 --kn0 1e-3 --r1 40 --vdf-radius 50)
kinescape_cli_test(run_model_unknown EXIT 2 REGEX "collision model 'xyz' is unknown \\(accepted: hs, vhs, vss\\)" ONE_LINE
  ARGS run --lambda0 2 --kn0 1e-3 --model xyz)
kinescape_cli_test(run_collisions_unknown EXIT 2 REGEX "--collisions 'maybe' is unknown \\(accepted: on, off\\)" ONE_LINE
  ARGS run --lambda0 2 --kn0 1e-3 --collisions maybe)
kinescape_cli_test(run_progress_unknown EXIT 2 REGEX "--progress 'sometimes' is unknown \\(accepted: never, auto, always\\)"
  ONE_LINE ARGS run --lambda0 2 --kn0 1e-3 --progress sometimes)
kinescape_cli_test(run_unknown_option EXIT 2 REGEX "unrecognised option '--frobnicate'" ONE_LINE
  ARGS run --lambda0 2 --kn0 1e-3 --frobnicate)
kinescape_cli_test(run_missing_kn0 EXIT 2 REGEX "missing required option --kn0" ONE_LINE ARGS run --lambda0 2)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/run_malformed.ini "lambda0 = 2\nkn0 0.001\n")
kinescape_cli_test(run_config_malformed EXIT 2 REGEX "run_malformed.ini.*invalid line 'kn0 0.001'" ONE_LINE
  ARGS run --config ${CMAKE_CURRENT_BINARY_DIR}/run_malformed.ini)
kinescape_cli_test(run_checkpoint_minutes_zero EXIT 2
  REGEX "checkpoint-minutes = 0 is out of range \\(accepted: checkpoint-minutes > 0, finite\\)" ONE_LINE
  ARGS run --lambda0 2 --kn0 1e-3 --checkpoint-minutes 0)
kinescape_cli_test(run_replay_missing EXIT 2 REGEX "--replay file 'no_such_run.json' cannot be read" ONE_LINE
  ARGS run --replay no_such_run.json)
kinescape_cli_test(run_negative_seed EXIT 2 REGEX "seed = -1 is out of range \\(accepted: seed >= 0\\)" ONE_LINE
                   ARGS run --lambda0 1 --kn0 0.01 --seed=-1)
kinescape_cli_test(run_out_not_creatable EXIT 2 REGEX "--out '/proc/kinescape-no/x' cannot be created" ONE_LINE
                   ARGS run --lambda0 1 --kn0 0.01 --out /proc/kinescape-no/x)
kinescape_cli_test(run_replay_with_physics EXIT 2 REGEX "--lambda0 cannot be combined with --replay" ONE_LINE
                   ARGS run --replay whatever.json --lambda0 3)
# A coarse warm-up coarser than the default: the run goes on, with a warning naming the measured bias.
kinescape_cli_test(run_coarse_warmup_warns EXIT 3
  REGEX "warning: warmup-split = 15 leaves 2 molecules per cell at n0 in the coarse warm-up \\(fewer than 6\\): two per cell were measured to bias"
  ARGS run --lambda0 2.5 --kn0 0.01 --r1 12 --warmup-split 15 --max-time 0.5 --progress never
       --out ${CMAKE_CURRENT_BINARY_DIR}/run_coarse_warmup_warns)
