kinescape_cli_test(no_subcommand EXIT 2 REGEX "kinescape: error: no subcommand" ONE_LINE)
kinescape_cli_test(unknown_subcommand EXIT 2 REGEX "unknown subcommand 'frobnicate'.*accepted:" ONE_LINE ARGS frobnicate)
kinescape_cli_test(top_help EXIT 0 REGEX "Subcommands:" ARGS --help)
kinescape_cli_test(version EXIT 0 REGEX "kinescape [0-9]+\\.[0-9]+" ARGS --version)
