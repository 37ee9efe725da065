#pragma once
/// \file
/// Base64 (RFC 4648, with padding): of single-precision floats stored little-endian, the compact
/// form of recorded body poses in poses.jsonl, which the report's page decodes into a
/// Float32Array without parsing numbers; of bytes, the plots inlined in report.html.

#include <partrace/compilation.hpp>

#include <bit>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace partrace::io::detail {

inline constexpr std::string_view base64_alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

/// `bytes` as base64.
PARTRACE_DECL std::string bytes_to_base64(std::span<const std::uint8_t> bytes);

/// The floats `values` as base64 of their little-endian IEEE-754 bytes.
PARTRACE_DECL std::string floats_to_base64(std::span<const float> values);

/// The floats of base64 text written by floats_to_base64; nothing when the text is not base64
/// of a whole number of floats.
PARTRACE_DECL std::optional<std::vector<float>> base64_to_floats(std::string_view text);

}  // namespace partrace::io::detail

#ifndef PARTRACE_SEPARATE_COMPILATION
#include <partrace/io/detail/impl/base64.ipp>
#endif
