#pragma once
// One function per subcommand, each in its own cmd_<name>.cpp. argv[0] is the subcommand name.
namespace kinescape::cli {
int run_demo(int argc, char** argv);
int run_scale(int, char**);
int run_jeans(int, char**);
int run_run(int, char**);
int run_profile(int, char**);
int run_check(int, char**);
int run_body(int, char**);
int run_table(int, char**);
int run_sweep(int, char**);
}  // namespace kinescape::cli
