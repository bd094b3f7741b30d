// The case list of a figure profile, expanded for `kinescape sweep` as scripts/figure expands it.
#include "kinescape/error.hpp"
#include "kinescape/io/sweep_cases.hpp"

#include <doctest/doctest.h>

#include <cstdio>
#include <fstream>
#include <string>

using namespace kinescape::io;

namespace {

std::string write_profile(const std::string& text) {
  const std::string path = "test_sweep_cases_profile.ini";
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::string& text) {
  try {
    read_sweep_cases(write_profile(text));
  } catch (const kinescape::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("a sweep expands its values into the run template, with per-value overrides and replicas") {
  const auto cases = read_sweep_cases(write_profile(
      "# comment\n[sweep lambda]\nvalues = 0 2.5\nrun = --lambda0 {} --kn0 1e-2\n  --r1 12\n"
      "run.2.5 = --lambda0 2.5 --kn0 3e-3\nreplicas = 3\n\n[case free]\nrun = --lambda0 1 --kn0 10\n"));
  REQUIRE(cases.size() == 3);
  CHECK(cases[0].name == "lambda@0");
  CHECK(cases[0].args == "--lambda0 0 --kn0 1e-2 --r1 12");
  CHECK(cases[0].replicas == 3);
  CHECK(cases[1].args == "--lambda0 2.5 --kn0 3e-3");
  CHECK(cases[2].name == "free");
  CHECK(cases[2].replicas == 1);
  CHECK(replica_name(cases[0], 2) == "lambda@0.2");
  CHECK(replica_name(cases[2], 1) == "free");
}

TEST_CASE("a sweep value may take its own replicas (replicas.<value>), as it takes its own run line") {
  const auto cases = read_sweep_cases(
      write_profile("[sweep lambda]\nvalues = 3 10\nrun = --lambda0 {} --kn0 3e-3\nreplicas.10 = 4\n"));
  REQUIRE(cases.size() == 2);
  CHECK(cases[0].replicas == 1);
  CHECK(cases[1].replicas == 4);
  CHECK(replica_name(cases[1], 4) == "lambda@10.4");
  CHECK(error_of("[sweep a]\nvalues = 1 2\nrun = --lambda0 {}\nreplicas.2 = x\n") ==
        "test_sweep_cases_profile.ini:4: [sweep a] replicas.2 = 'x' (accepted: 1, 2, ...)");
}

TEST_CASE("malformed profiles are one-line errors naming the file and line") {
  CHECK(error_of("[figure]\ntitle = x\n") ==
        "test_sweep_cases_profile.ini:1: section [figure] (accepted: [sweep NAME] or [case NAME])");
  CHECK(error_of("[sweep a]\nvalues = 1\n") == "test_sweep_cases_profile.ini:1: [sweep a] has no 'run'");
  CHECK(error_of("[case a]\nrun = --lambda0 1\nreplicas = 0\n") ==
        "test_sweep_cases_profile.ini:3: [case a] replicas = '0' (accepted: 1, 2, ...)");
  CHECK(error_of("[case a]\nrun = x\n[case a]\nrun = y\n") ==
        "test_sweep_cases_profile.ini:3: section case a is declared twice (first at line 1)");
  CHECK(error_of("") == "profile 'test_sweep_cases_profile.ini' declares no cases");
}
