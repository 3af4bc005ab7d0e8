// Network files, format "multinav-net/1" (docs/training.md): a small JSON document with the
// activation constants, the present hidden neurons and their weights (for people), the genome as a
// bit string (authoritative), and how the network was trained.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "planners/genome.hpp"
#include "planners/nn_network.hpp"
#include "planners/training_options.hpp"

namespace multinav {

inline constexpr std::string_view kNetworkFormat = "multinav-net/1";
/// Largest network file accepted [bytes].
inline constexpr std::size_t kMaxNetworkFileBytes = 1u << 20;

/// How a network was made: enough to rerun the training and get the same file byte for byte.
struct TrainingRecord {
  /// The options the network was trained with; `weights` is the file's weight_range.
  TrainingOptions options;
  /// Fitness of this network on the training set (minimised).
  double best_fitness = 0.0;
  /// The `multinav train` options that reproduce this file (add `--out FILE`).
  std::string command;
};

struct NetworkFile {
  /// The network the genome decodes to (under `weight_range`).
  Network net;
  BitString genome;
  TrainingRecord training;
};

/// Builds a file's content from a genome: decodes it and fills `net`.
NetworkFile make_network_file(const BitString& genome, WeightRange range,
                              const TrainingRecord& training);

/// The file's text: pretty JSON, keys in the documented order, newline-terminated. Deterministic.
std::string format_network_file(const NetworkFile& file);

/// Parses and validates a network file's text; `source` names the file in messages. Throws
/// InputError naming the source and the field (wrong type, length, non-finite or
/// out-of-range value, listed weights or neurons not matching the genome, unknown keys).
NetworkFile parse_network_file(const std::string& text, const std::string& source);

/// Reads and parses a network file; every problem (also a missing or unreadable file) is thrown as
/// InputError naming the file.
NetworkFile load_network_file(const std::string& path);

/// The network shipped with multinav (planners/networks/default.json, embedded at build time);
/// empty when the build had none.
std::string_view default_network_text();

}  // namespace multinav
