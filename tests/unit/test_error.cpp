#include "kinescape/error.hpp"

#include <doctest/doctest.h>

#include <limits>

using kinescape::InputError;

TEST_CASE("range checks name the value and the accepted range") {
  CHECK_NOTHROW(kinescape::require_at_least("lambda0", 0.0, 0.0));
  CHECK_THROWS_WITH_AS(kinescape::require_at_least("lambda0", -1.0, 0.0),
                       "lambda0 = -1 is out of range (accepted: lambda0 >= 0, finite)", InputError);
  CHECK_THROWS_AS(kinescape::require_at_least("lambda0", std::numeric_limits<double>::quiet_NaN(), 0.0),
                  InputError);
  CHECK_THROWS_AS(kinescape::require_positive("kn0", 0.0), InputError);
  CHECK_THROWS_WITH_AS(kinescape::require_between("S", 4.0, 0.0, 3.0), "S = 4 is out of range (accepted: 0 <= S <= 3)",
                       InputError);
  CHECK_THROWS_AS(kinescape::require_positive("T0", std::numeric_limits<double>::infinity()), InputError);
}
