#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

/// The one parser of the values of config keys — numbers, whole numbers, booleans, durations and
/// enumerations — for every key of every command (the rig's keys, the rig file's, the emulator's,
/// a sweep file's), with one message format: "<key>: '<text>' is not a number", "<key> = <value>
/// is out of range; allowed: <range>".
///
/// Spellings accepted everywhere:
/// - numbers: the whole text as std::from_chars reads a double ("1e-3", "-0.5", "inf", "nan");
///   ranges (and so whether inf or nan is allowed) are the key's (config::Interval);
/// - whole numbers: a decimal integer, or a number that is whole ("1e9" is 1000000000);
/// - booleans: true | false, also yes | no, on | off, 1 | 0; written back as true | false;
/// - durations: seconds as a number (keys say "[s]"); a duration the device holds in whole
///   milliseconds must be one ("0.0105" is refused for a heartbeat period);
/// - enumerations: one of the key's names, exactly.
namespace forcesync::config {

/// The value as the key tables show it: 12 significant digits ("0.001", "1e-06"); "" for NaN
/// (an unset value of a rig file).
std::string FormatNumber(double v);
/// A short form for ranges: %g with the exponent trimmed ("1e-6", "1e6", "0.1").
std::string FormatShort(double v);

/// The whole of `text` as a double; std::invalid_argument "<key>: '<text>' is not a number".
double ParseNumber(std::string_view key, std::string_view text);
/// The same, finite: also "<key>: '<text>' is not a finite number" for inf and nan.
double ParseFiniteNumber(std::string_view key, std::string_view text);
/// `text` as a finite double if the whole of it is one (a value that may be a number or a name).
std::optional<double> NumberIn(std::string_view text);
/// A whole number in [lo, hi]; std::invalid_argument "<key>: '<text>' is not a whole number" or
/// "<key> = <text> is out of range; allowed: <lo> to <hi>".
std::int64_t ParseWhole(std::string_view key, std::string_view text, std::int64_t lo,
                        std::int64_t hi);
/// true | yes | on | 1 and false | no | off | 0; std::invalid_argument naming the key and the
/// allowed spellings otherwise.
bool ParseBool(std::string_view key, std::string_view text);
/// "true" | "false".
std::string_view BoolText(bool value);
/// A duration in seconds that is a whole number of milliseconds in [lo, hi] ms.
std::chrono::milliseconds ParseMilliseconds(std::string_view key, std::string_view text,
                                            std::int64_t lo_ms, std::int64_t hi_ms);
/// The index of `text` in `names`; std::invalid_argument "<key>: '<text>' is unknown; allowed:
/// a, b, c" otherwise.
std::size_t ParseChoice(std::string_view key, std::string_view text,
                        std::span<const std::string_view> names);
/// "a | b | c".
std::string ChoicesText(std::span<const std::string_view> names);

/// Throws std::invalid_argument "<key> = <value> is out of range; allowed: <allowed>" unless ok.
void Require(bool ok, std::string_view key, double value, const std::string& allowed);

}  // namespace forcesync::config
