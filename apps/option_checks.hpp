#pragma once
// Number checks of the `dec` program's options, in place of CLI11's
// NonNegativeNumber and PositiveNumber: those print their bounds in full
// ("not in range 0.000000 to 1797693134862315708145274237317043567980...")
// and PositiveNumber's lower bound, the smallest double, as 0.000000.

#include <CLI/CLI.hpp>

#include <cmath>
#include <string>

namespace dec::cli {

/// A finite number ≥ 0: "Value -1 must be >= 0".
inline const CLI::Validator non_negative_number(
    [](std::string& text) -> std::string {
      double value = 0;
      if (!CLI::detail::lexical_cast(text, value)) return "Value " + text + " is not a number";
      if (!std::isfinite(value)) return "Value " + text + " is not a finite number";
      return value >= 0 ? std::string() : "Value " + text + " must be >= 0";
    },
    "NONNEGATIVE");

/// A finite number > 0: "Value 0 must be > 0".
inline const CLI::Validator positive_number(
    [](std::string& text) -> std::string {
      double value = 0;
      if (!CLI::detail::lexical_cast(text, value)) return "Value " + text + " is not a number";
      if (!std::isfinite(value)) return "Value " + text + " is not a finite number";
      return value > 0 ? std::string() : "Value " + text + " must be > 0";
    },
    "POSITIVE");

}  // namespace dec::cli
