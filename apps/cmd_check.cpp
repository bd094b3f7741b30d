// `kinescape check`: judges the published claims of a claims file against the run outputs of a figure.
#include "cli.hpp"
#include "commands.hpp"
#include "kinescape/error.hpp"
#include "kinescape/io/claims.hpp"

#include <nlohmann/json.hpp>

#include <iostream>
#include <string>

namespace kinescape::cli {

namespace {

constexpr const char* usage =
    "Usage: kinescape check --claims FILE --data DIR [--profile quick|standard|paper] [--details]\n"
    "  Measures every claim of FILE from the run outputs DIR/<case>/{profile.dat,run.json} and prints one line\n"
    "  per claim (id, measured value +- standard error, expectation, PASS | FAIL | NOT-RUN (its case has no run\n"
    "  output) | NOT-CHECKED (reason)) and 'N passed, N failed, ... N not checked[, N not run]' (--json: the same\n"
    "  as JSON). Exit status 1 when a claim checked at the profile fails or is not run.";

}  // namespace

int run_check(int argc, char** argv) {
  po::options_description opts("check options");
  // clang-format off
  opts.add_options()
      ("claims", po::value<std::string>(), "claims file (validation/claims/*.ini)")
      ("data", po::value<std::string>(), "directory holding one run output directory per case")
      ("profile", po::value<std::string>()->default_value("standard"), "fidelity profile: quick | standard | paper")
      ("details", "print under each claim where and how it was measured");
  // clang-format on
  po::variables_map vm;
  std::string quantities = "\n  Quantities:";
  for (const auto& q : io::quantities()) quantities += "\n    " + std::string(q.name) + ": " + std::string(q.description);
  if (!parse(argc, argv, usage + quantities, opts, vm)) return exit_ok;
  const auto claims = io::read_claims(required<std::string>(vm, "claims"));
  const auto data = required<std::string>(vm, "data");
  const auto profile = vm["profile"].as<std::string>();
  const bool json = vm.count("json") > 0;
  int passed = 0, failed = 0, skipped = 0, disagree = 0, not_run = 0;
  nlohmann::ordered_json results = nlohmann::ordered_json::array();
  for (const auto& claim : claims) {
    const io::ClaimResult r = io::evaluate(claim, data, profile);
    (r.verdict == io::Verdict::pass          ? passed
     : r.verdict == io::Verdict::fail        ? failed
     : r.verdict == io::Verdict::disagrees   ? disagree
     : r.verdict == io::Verdict::not_run     ? not_run
                                             : skipped) += 1;
    if (json) {
      const char* verdicts[] = {"PASS", "FAIL", "NOT-CHECKED", "DISAGREES", "NOT-RUN"};
      nlohmann::ordered_json j{{"id", r.id},
                               {"claim", claim.text},
                               {"quantity", claim.quantity},
                               {"verdict", verdicts[static_cast<int>(r.verdict)]}};
      if (r.measured) {
        j["value"] = r.measured->value;
        j["err"] = r.measured->err;
        if (r.measured->r > 0) j["r"] = r.measured->r;
        j["detail"] = r.measured->detail;
      }
      j["expected"] = r.expected;
      j["sigmas"] = r.sigmas;
      j["reason"] = r.reason;
      results.push_back(j);
      continue;
    }
    std::cout << io::format_result(r) << '\n';
    if (vm.count("details")) {
      std::cout << "          " << claim.text << '\n';
      if (r.measured) std::cout << "          measured: " << r.measured->detail << '\n';
      if (r.verdict != io::Verdict::not_checked && !r.reason.empty()) std::cout << "          " << r.reason << '\n';
    }
  }
  if (json)
    std::cout << nlohmann::ordered_json{{"profile", profile}, {"claims", results}, {"passed", passed},
                                        {"failed", failed}, {"disagrees", disagree}, {"not_checked", skipped},
                                        {"not_run", not_run}}
                     .dump(2)
              << '\n';
  else
    std::cout << passed << " passed, " << failed << " failed, " << disagree << " documented disagreements, " << skipped
              << " not checked" << (not_run > 0 ? ", " + std::to_string(not_run) + " not run" : "") << '\n';
  return failed + not_run > 0 ? 1 : exit_ok;
}

}  // namespace kinescape::cli
