// The paper's 850-bit genome of a network (SPEC section 5).
//
// Layout (bit 0 first, as the paper counts from its 1st bit):
//   bits   0..9    c1   (input-layer activation constant)
//   bits  10..19   c2   (hidden layer)
//   bits  20..29   c3   (output layer)
//   then 20 blocks of 41 bits, block j (0-based) starting at bit 30 + 41 j:
//     +0           presence of hidden neuron j (1 = present)
//     +1..10       v1j  (closeness -> hidden j)
//     +11..20      v2j  (frontness -> hidden j)
//     +21..30      wj1  (hidden j -> deviation)
//     +31..40      wj2  (hidden j -> acceleration)
// Every 10-bit field is an unsigned integer, most significant bit first (the field's lowest bit
// index holds 2^9), decoded linearly: value = lo + (hi - lo) * code / 1023, so codes 0 and 1023
// give exactly lo and hi. Constants use [0.1, 15]; weights [0, 1] (or [-1, 1] with
// WeightRange::symmetric).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "planners/nn_network.hpp"

namespace multinav {

class JsonReader;

inline constexpr int kGenomeBits = 850;
inline constexpr int kFieldBits = 10;
inline constexpr unsigned kFieldMax = (1u << kFieldBits) - 1;  // 1023
inline constexpr int kConstantsBits = 3 * kFieldBits;          // 30
inline constexpr int kNeuronBlockBits = 1 + 4 * kFieldBits;    // 41
static_assert(kConstantsBits + kMaxHiddenNeurons * kNeuronBlockBits == kGenomeBits);

/// A bit string, one bit per element (0 or 1), bit 0 first.
using BitString = std::vector<std::uint8_t>;

/// First bit of activation constant k (0..2).
constexpr int constant_bit(int k) {
  return k * kFieldBits;
}
/// The presence bit of hidden neuron j (0..19).
constexpr int presence_bit(int j) {
  return kConstantsBits + j * kNeuronBlockBits;
}
/// First bit of weight f of hidden neuron j: f = 0 v1j, 1 v2j, 2 wj1, 3 wj2.
constexpr int weight_bit(int j, int f) {
  return presence_bit(j) + 1 + f * kFieldBits;
}

/// Reads the 10-bit field starting at `offset` (most significant bit first).
unsigned read_field(std::span<const std::uint8_t> bits, int offset);
/// Writes `code` (<= 1023) into the 10-bit field starting at `offset`.
void write_field(std::span<std::uint8_t> bits, int offset, unsigned code);

/// lo + (hi - lo) * code / 1023.
double decode_linear(unsigned code, double lo, double hi);
/// The code whose decoded value is nearest to `value` (clamped into [lo, hi]).
unsigned encode_linear(double value, double lo, double hi);

/// Genome -> network. Throws std::invalid_argument unless bits has 850 elements, each 0 or 1.
Network decode_genome(std::span<const std::uint8_t> bits, WeightRange range = WeightRange::unit);
/// Network -> genome: each value to its nearest code. decode(encode(decode(g))) == decode(g) and
/// encode(decode(g)) == g for every genome g.
BitString encode_genome(const Network& net);

/// The genome with the weight bits of absent neurons cleared: two genomes with the same canonical
/// form decode to networks that compute the same function (used to skip re-evaluations).
BitString canonical_genome(std::span<const std::uint8_t> bits);

/// "0101...", bit 0 first.
std::string bits_to_string(std::span<const std::uint8_t> bits);
/// Parses a '0'/'1' string; throws std::invalid_argument naming `what` on any other character.
BitString bits_from_string(const std::string& text, const std::string& what);
/// A file's bit string of exactly `bits` '0'/'1' characters (a genome in a network file or a GA
/// checkpoint); throws InputError naming `field`.
BitString read_bit_string(const JsonReader& in, const nlohmann::json& value, int bits,
                          const std::string& field);

}  // namespace multinav
