#include "planners/genome.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "scenes/foundation/json_input.hpp"

namespace multinav {

unsigned read_field(std::span<const std::uint8_t> bits, int offset) {
  unsigned code = 0;
  for (int b = 0; b < kFieldBits; ++b) code = (code << 1) | (bits[offset + b] & 1u);
  return code;
}

void write_field(std::span<std::uint8_t> bits, int offset, unsigned code) {
  for (int b = 0; b < kFieldBits; ++b) {
    bits[offset + b] = static_cast<std::uint8_t>((code >> (kFieldBits - 1 - b)) & 1u);
  }
}

double decode_linear(unsigned code, double lo, double hi) {
  // Written so that code 1023 gives exactly hi (lo + (hi - lo) * 1 may round differently).
  if (code >= kFieldMax) return hi;
  return lo + (hi - lo) * (static_cast<double>(code) / kFieldMax);
}

unsigned encode_linear(double value, double lo, double hi) {
  if (!(value > lo)) return 0;
  if (!(value < hi)) return kFieldMax;
  const double x = (value - lo) / (hi - lo) * kFieldMax;
  unsigned code = static_cast<unsigned>(std::lround(x));
  code = std::min(code, kFieldMax);
  // lround's nearest in code space may not be nearest after decoding rounding; check neighbours.
  auto err = [&](unsigned k) { return std::abs(decode_linear(k, lo, hi) - value); };
  if (code > 0 && err(code - 1) < err(code)) --code;
  if (code < kFieldMax && err(code + 1) < err(code)) ++code;
  return code;
}

namespace {

void check_bits(std::span<const std::uint8_t> bits) {
  if (bits.size() != static_cast<std::size_t>(kGenomeBits)) {
    throw std::invalid_argument("genome has " + std::to_string(bits.size()) + " bits, expected " +
                                std::to_string(kGenomeBits));
  }
  for (std::size_t i = 0; i < bits.size(); ++i) {
    if (bits[i] > 1) {
      throw std::invalid_argument("genome bit " + std::to_string(i) + " is not 0 or 1");
    }
  }
}

}  // namespace

Network decode_genome(std::span<const std::uint8_t> bits, WeightRange range) {
  check_bits(bits);
  Network net;
  net.weight_range = range;
  for (int k = 0; k < 3; ++k) {
    net.c[k] = decode_linear(read_field(bits, constant_bit(k)), kActivationMin, kActivationMax);
  }
  const double lo = weight_min(range), hi = weight_max(range);
  for (int j = 0; j < kMaxHiddenNeurons; ++j) {
    HiddenNeuron& n = net.hidden[j];
    n.present = bits[presence_bit(j)] == 1;
    n.v1 = decode_linear(read_field(bits, weight_bit(j, 0)), lo, hi);
    n.v2 = decode_linear(read_field(bits, weight_bit(j, 1)), lo, hi);
    n.w1 = decode_linear(read_field(bits, weight_bit(j, 2)), lo, hi);
    n.w2 = decode_linear(read_field(bits, weight_bit(j, 3)), lo, hi);
  }
  return net;
}

BitString encode_genome(const Network& net) {
  BitString bits(kGenomeBits, 0);
  for (int k = 0; k < 3; ++k) {
    write_field(bits, constant_bit(k), encode_linear(net.c[k], kActivationMin, kActivationMax));
  }
  const double lo = weight_min(net.weight_range), hi = weight_max(net.weight_range);
  for (int j = 0; j < kMaxHiddenNeurons; ++j) {
    const HiddenNeuron& n = net.hidden[j];
    bits[presence_bit(j)] = n.present ? 1 : 0;
    write_field(bits, weight_bit(j, 0), encode_linear(n.v1, lo, hi));
    write_field(bits, weight_bit(j, 1), encode_linear(n.v2, lo, hi));
    write_field(bits, weight_bit(j, 2), encode_linear(n.w1, lo, hi));
    write_field(bits, weight_bit(j, 3), encode_linear(n.w2, lo, hi));
  }
  return bits;
}

BitString canonical_genome(std::span<const std::uint8_t> bits) {
  check_bits(bits);
  BitString out(bits.begin(), bits.end());
  for (int j = 0; j < kMaxHiddenNeurons; ++j) {
    if (out[presence_bit(j)] == 1) continue;
    std::fill_n(out.begin() + presence_bit(j) + 1, 4 * kFieldBits, std::uint8_t{0});
  }
  return out;
}

std::string bits_to_string(std::span<const std::uint8_t> bits) {
  std::string s(bits.size(), '0');
  for (std::size_t i = 0; i < bits.size(); ++i) s[i] = bits[i] ? '1' : '0';
  return s;
}

BitString read_bit_string(const JsonReader& in, const nlohmann::json& value, int bits,
                          const std::string& field) {
  const std::string text = in.string(value, field);
  if (text.size() != static_cast<std::size_t>(bits)) {
    in.fail(field,
            "has " + std::to_string(text.size()) + " bits, expected " + std::to_string(bits));
  }
  if (const std::size_t i = text.find_first_not_of("01"); i != std::string::npos) {
    in.fail(field, "character " + std::to_string(i) + " is not '0' or '1'");
  }
  return bits_from_string(text, field);
}

BitString bits_from_string(const std::string& text, const std::string& what) {
  BitString bits(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '0' && text[i] != '1') {
      throw std::invalid_argument(what + ": character " + std::to_string(i) + " is not '0' or '1'");
    }
    bits[i] = text[i] == '1' ? 1 : 0;
  }
  return bits;
}

}  // namespace multinav
