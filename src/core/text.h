// Text helpers every layer shares: strict number parsing for command-line values and messages that
// echo user input safely (shortened, valid UTF-8).
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace pipeclimb::text {

/// A decimal number as a user writes one: [+-] digits [. digits] [e|E [+-] digits], nothing else
/// (no hex, no "nan"/"inf", no white space or trailing characters); nullopt otherwise or when it
/// does not fit a finite double.
std::optional<double> ParseDecimal(std::string_view s);

/// A whole number: [+-] digits, within long long; nullopt otherwise.
std::optional<long long> ParseWhole(std::string_view s);

/// `s` with every byte sequence that is not valid UTF-8 replaced by U+FFFD (file names are bytes:
/// they go into JSON and HTML through this).
std::string ValidUtf8(std::string_view s);

/// A user's value for a message: valid UTF-8, at most `max_chars` characters (then "...").
std::string Shown(std::string_view s, std::size_t max_chars = 40);

/// A number for a message: up to 10 significant digits, never hundreds of them.
std::string ShownNumber(double v);

/// The extension of a path's file name in lower case, with its dot (".ply"; "" when none).
std::string LowerExtension(std::string_view path);

}  // namespace pipeclimb::text
