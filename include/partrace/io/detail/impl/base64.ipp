#pragma once
/// \file
/// Definitions of partrace/io/detail/base64.hpp: compiled once with PARTRACE_SEPARATE_COMPILATION, else inline.

#include <partrace/io/detail/base64.hpp>

namespace partrace::io::detail {

PARTRACE_DECL std::string bytes_to_base64(std::span<const std::uint8_t> bytes) {
  std::string text;
  text.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t left = bytes.size() - i;
    const std::uint32_t chunk =
        (std::uint32_t{bytes[i]} << 16) | (left > 1 ? std::uint32_t{bytes[i + 1]} << 8 : 0) | (left > 2 ? std::uint32_t{bytes[i + 2]} : 0);
    text += base64_alphabet[(chunk >> 18) & 63];
    text += base64_alphabet[(chunk >> 12) & 63];
    text += left > 1 ? base64_alphabet[(chunk >> 6) & 63] : '=';
    text += left > 2 ? base64_alphabet[chunk & 63] : '=';
  }
  return text;
}

PARTRACE_DECL std::string floats_to_base64(std::span<const float> values) {
  std::vector<std::uint8_t> bytes;
  bytes.reserve(values.size() * 4);
  for (float value : values) {
    const auto bits = std::bit_cast<std::uint32_t>(value);
    for (int shift = 0; shift < 32; shift += 8) bytes.push_back(static_cast<std::uint8_t>(bits >> shift));
  }
  return bytes_to_base64(bytes);
}

PARTRACE_DECL std::optional<std::vector<float>> base64_to_floats(std::string_view text) {
  if (text.size() % 4 != 0) return std::nullopt;
  std::vector<std::uint8_t> bytes;
  bytes.reserve(text.size() / 4 * 3);
  for (std::size_t i = 0; i < text.size(); i += 4) {
    std::uint32_t chunk = 0;
    int padding = 0;
    for (std::size_t k = 0; k < 4; ++k) {
      const char c = text[i + k];
      std::uint32_t digit = 0;
      if (c == '=' && i + 4 == text.size() && k >= 2) {
        ++padding;
      } else {
        const std::size_t found = base64_alphabet.find(c);
        if (found == std::string_view::npos || padding > 0) return std::nullopt;
        digit = static_cast<std::uint32_t>(found);
      }
      chunk = (chunk << 6) | digit;
    }
    bytes.push_back(static_cast<std::uint8_t>(chunk >> 16));
    if (padding < 2) bytes.push_back(static_cast<std::uint8_t>(chunk >> 8));
    if (padding < 1) bytes.push_back(static_cast<std::uint8_t>(chunk));
  }
  if (bytes.size() % 4 != 0) return std::nullopt;
  std::vector<float> values(bytes.size() / 4);
  for (std::size_t v = 0; v < values.size(); ++v) {
    std::uint32_t bits = 0;
    for (int b = 3; b >= 0; --b) bits = (bits << 8) | bytes[v * 4 + b];
    values[v] = std::bit_cast<float>(bits);
  }
  return values;
}

}  // namespace partrace::io::detail
