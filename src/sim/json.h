// JSON text for the files the tools write (summary.json, metrics.json).
#pragma once

#include <string>

namespace lipmwalk::sim {

/// `s` as a JSON string literal, quotes included: `"` and `\` escaped, a newline as \n, other
/// control characters as \u00XX; everything else (UTF-8 included) as it is.
std::string JsonQuote(const std::string& s);

}  // namespace lipmwalk::sim
