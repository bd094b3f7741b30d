#include "cli.hpp"

#include "kinescape/error.hpp"

#include <fstream>
#include <iostream>

namespace kinescape::cli {

void throw_missing(const std::string& name) { throw InputError("missing required option --" + name); }

bool parse(int argc, char** argv, const std::string& usage, po::options_description& options,
           po::variables_map& vm) {
  po::options_description common("Common options");
  common.add_options()("help,h", "show this help and exit")("json", "print JSON instead of a table")(
      "config", po::value<std::string>(), "INI file with the same options (command line wins)");
  po::options_description all;
  all.add(options).add(common);
  try {
    po::store(po::command_line_parser(argc, argv).options(all).run(), vm);
    if (vm.count("help")) {
      std::cout << usage << "\n\n" << all << '\n';
      return false;
    }
    if (vm.count("config")) {
      const auto path = vm["config"].as<std::string>();
      std::ifstream in(path);
      if (!in) throw InputError("config file '" + path + "' cannot be read");
      try {
        po::store(po::parse_config_file(in, options, /*allow_unregistered=*/false), vm);
      } catch (const po::error& e) {
        throw InputError("config file '" + path + "': " + e.what());
      }
    }
    po::notify(vm);
  } catch (const po::error& e) {
    throw InputError(e.what());
  }
  return true;
}

void emit(const io::Report& report, const po::variables_map& vm) {
  if (vm.count("json"))
    std::cout << report.to_json().dump(2) << '\n';
  else
    report.print_table(std::cout);
}

}  // namespace kinescape::cli
