#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace maxinfo::core {

// Parses a whole string as a double (decimal, exponent, inf/nan and YAML's .inf/.nan);
// nullopt on any trailing garbage, so "1.5abc" is never read as 1.5.
std::optional<double> parse_double(std::string_view text);

// Parses a whole string as a base-10 signed 64-bit integer; nullopt if not one or out of range.
std::optional<std::int64_t> parse_int64(std::string_view text);

// Parses a whole string as a base-10 unsigned 64-bit integer (no sign); nullopt otherwise.
std::optional<std::uint64_t> parse_uint64(std::string_view text);

// Whether text (spaces and one sign aside) is an integer written as YAML 1.1 or C would read
// it in another base: a leading zero (010, 00), or a 0x, 0o or 0b prefix. parse_int64 reads
// 010 as ten; a value a user writes is refused instead, since yaml-cpp and C read it as eight.
bool is_non_decimal_integer(std::string_view text);

// What a refusal of a non-decimal integer adds to "expected an integer": how to write one.
inline constexpr const char* kPlainDecimalNote =
    " written in plain decimal (no leading 0, no 0x, 0o or 0b: 010 is not read as octal)";

// The shortest text that reads back to exactly the same double ("inf", "-inf", "nan" for
// non-finite values).
std::string format_double(double value);

}  // namespace maxinfo::core
