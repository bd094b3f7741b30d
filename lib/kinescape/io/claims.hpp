#pragma once
// Published claims as data (validation/claims/*.ini) and their check against run outputs.
//
// A claims file is INI: one [ID] section per claim, `key = value` lines, '#' comment lines, and indented
// lines continuing the previous value. Keys:
//   claim            the claim in words                          quantity  what is measured (see quantities())
//   rationale        why the tolerance is what it is             sigmas    error bars the verdict must clear (2)
//   expect           the expected value, e.g. "> 2", "< 0.5", "in [0.78, 0.86]", "not in [0.9, 1.1]",
//                    "0.82 +- 0.04", "0.82 +- 5%"; expect.<profile> overrides it for one profile
//   status.<profile> for each of quick, standard, paper: "checked", "not-checked: <reason>" or
//                    "disagrees: <evidence>" (checked; a failure is reported as a documented disagreement)
// Any other key is a parameter of the quantity (e.g. case = collisional).
#include "kinescape/io/quantities.hpp"

#include <array>
#include <iosfwd>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace kinescape::io {

/// The fidelity profiles every claim states its status for.
inline constexpr std::array<std::string_view, 3> fidelity_profiles{"quick", "standard", "paper"};

/// The condition a measured value must meet.
class Expectation {
 public:
  /// Parses "> X", "< X", "in [A, B]", "not in [A, B]", "X +- T" or "X +- P%"; InputError otherwise.
  static Expectation parse(std::string_view text);
  /// True when every value of [value - sigmas err, value + sigmas err] meets the condition.
  bool holds(double value, double err, double sigmas) const;
  /// The condition as written.
  const std::string& text() const { return text_; }

 private:
  enum class Kind { greater, less, inside, outside };
  Kind kind_ = Kind::greater;
  double lo_ = 0, hi_ = 0;
  std::string text_;
};

/// Whether a claim is checked at a profile, and if not, why.
struct ProfileStatus {
  bool checked = false;
  std::string reason;         ///< why not checked, or the evidence of a disagreement
  bool disagreement = false;  ///< checked, and our careful result is known to differ from the paper
};

struct Claim {
  std::string id, text, quantity, rationale;
  double sigmas = 2;
  std::map<std::string, std::string> parameters;      ///< quantity-specific keys
  std::map<std::string, Expectation> expectations;    ///< per profile (every checked one)
  std::map<std::string, ProfileStatus> status;        ///< per profile, all of fidelity_profiles
  std::string location;                               ///< "file:line" of the section
};

/// Parses a claims file (source names it in messages). Each error is one line with file:line.
std::vector<Claim> parse_claims(std::istream& in, const std::string& source);
/// Reads and parses the claims file at path.
std::vector<Claim> read_claims(const std::string& path);

/// Measures claim.quantity from the run output directory data_dir/<case> (`case` is a parameter of the claim)
/// or, where they exist, from the independent replicas data_dir/<case>.1, <case>.2, ...: their mean, with the
/// larger of their scatter / sqrt(N) and the mean single-run error / sqrt(N). Throws MissingRun when a case has
/// no run output, InputError when the data do not allow the measurement.
Measured measure(const Claim& claim, const std::string& data_dir);

/// disagrees: a checked claim failed where a documented disagreement with the paper says it would (our
/// result kept, the evidence in the claim's status); it does not fail the figure. not_run: a checked claim
/// whose case has no run output (a profile computed in part); it fails the figure but is not a measured FAIL.
enum class Verdict { pass, fail, not_checked, disagrees, not_run };

struct ClaimResult {
  std::string id;
  std::optional<Measured> measured;  ///< empty when the measurement failed
  std::string expected;              ///< expectation text at the profile (empty if none)
  double sigmas = 2;
  Verdict verdict = Verdict::fail;
  std::string reason;                ///< why FAIL without a value, why NOT-RUN, or why NOT-CHECKED
};

/// Measures and judges one claim at a profile (one of fidelity_profiles).
ClaimResult evaluate(const Claim& claim, const std::string& data_dir, std::string_view profile);

/// "F5.a  1.42 +- 0.05  expected > 1.2 (2 sigma)  PASS" and, indented below, the measurement detail.
std::string format_result(const ClaimResult& result);

}  // namespace kinescape::io
