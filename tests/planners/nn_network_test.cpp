// Approach 1's network: genome layout and decoding, the forward pass, the input/output encoding,
// network files and the `nn` planner.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "../fleet_defaults.hpp"
#include "planners/genome.hpp"
#include "planners/nn_file.hpp"
#include "planners/nn_network.hpp"
#include "planners/nn_planner.hpp"
#include "scenes/foundation/rng.hpp"

namespace multinav {
namespace {

BitString random_genome(std::uint64_t seed) {
  Rng rng(seed);
  BitString g(kGenomeBits);
  for (auto& b : g) b = rng.next_u64() & 1u;
  return g;
}

TEST(Genome, LayoutMatchesThePaper) {
  EXPECT_EQ(constant_bit(0), 0);
  EXPECT_EQ(constant_bit(1), 10);
  EXPECT_EQ(constant_bit(2), 20);
  EXPECT_EQ(presence_bit(0), 30);
  EXPECT_EQ(weight_bit(0, 0), 31);
  EXPECT_EQ(weight_bit(0, 3), 61);
  EXPECT_EQ(presence_bit(1), 71);
  EXPECT_EQ(presence_bit(19), 30 + 19 * 41);
  EXPECT_EQ(weight_bit(19, 3) + kFieldBits, kGenomeBits);
}

TEST(Genome, FieldsAreMostSignificantBitFirst) {
  BitString g(kGenomeBits, 0);
  g[constant_bit(0)] = 1;  // 2^9
  EXPECT_EQ(read_field(g, constant_bit(0)), 512u);
  g[constant_bit(0) + 9] = 1;  // + 2^0
  EXPECT_EQ(read_field(g, constant_bit(0)), 513u);
  BitString h(kGenomeBits, 0);
  write_field(h, weight_bit(4, 2), 6u);  // ...0000000110
  EXPECT_EQ(h[weight_bit(4, 2) + 7], 1);
  EXPECT_EQ(h[weight_bit(4, 2) + 8], 1);
  EXPECT_EQ(h[weight_bit(4, 2) + 9], 0);
  int ones = 0;
  for (auto b : h) ones += b;
  EXPECT_EQ(ones, 2);
}

TEST(Genome, DecodesIntoTheRanges) {
  BitString zeros(kGenomeBits, 0), ones(kGenomeBits, 1);
  const Network lo = decode_genome(zeros), hi = decode_genome(ones);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(lo.c[k], kActivationMin);
    EXPECT_EQ(hi.c[k], kActivationMax);
  }
  EXPECT_EQ(lo.hidden_count(), 0);
  EXPECT_EQ(hi.hidden_count(), kMaxHiddenNeurons);
  EXPECT_EQ(lo.hidden[7].w2, 0.0);
  EXPECT_EQ(hi.hidden[7].w2, 1.0);
  EXPECT_EQ(decode_genome(zeros, WeightRange::symmetric).hidden[3].v1, -1.0);
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    const Network n = decode_genome(random_genome(seed));
    for (double c : n.c) {
      EXPECT_GE(c, kActivationMin);
      EXPECT_LE(c, kActivationMax);
    }
    for (const HiddenNeuron& h : n.hidden) {
      for (double w : {h.v1, h.v2, h.w1, h.w2}) {
        EXPECT_GE(w, 0.0);
        EXPECT_LE(w, 1.0);
      }
    }
  }
}

TEST(Genome, EachFieldDecodesFromItsOwnBits) {
  BitString g(kGenomeBits, 0);
  write_field(g, constant_bit(1), 1023);
  g[presence_bit(5)] = 1;
  write_field(g, weight_bit(5, 1), 1023);  // v2 of neuron 5
  write_field(g, weight_bit(6, 2), 1023);  // w1 of the absent neuron 6
  const Network n = decode_genome(g);
  EXPECT_EQ(n.c[0], kActivationMin);
  EXPECT_EQ(n.c[1], kActivationMax);
  EXPECT_EQ(n.c[2], kActivationMin);
  EXPECT_EQ(n.hidden_count(), 1);
  EXPECT_TRUE(n.hidden[5].present);
  EXPECT_EQ(n.hidden[5].v1, 0.0);
  EXPECT_EQ(n.hidden[5].v2, 1.0);
  EXPECT_EQ(n.hidden[5].w1, 0.0);
  EXPECT_FALSE(n.hidden[6].present);
  EXPECT_EQ(n.hidden[6].w1, 1.0);
  EXPECT_NEAR(decode_linear(511, 0.1, 15.0), 0.1 + 14.9 * 511.0 / 1023.0, 1e-12);
}

TEST(Genome, RoundTrips) {
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    const BitString g = random_genome(seed);
    for (WeightRange r : {WeightRange::unit, WeightRange::symmetric}) {
      const Network n = decode_genome(g, r);
      EXPECT_EQ(encode_genome(n), g) << "seed " << seed;
      const Network m = decode_genome(encode_genome(n), r);
      for (int k = 0; k < 3; ++k) EXPECT_EQ(m.c[k], n.c[k]);
      for (int j = 0; j < kMaxHiddenNeurons; ++j) {
        EXPECT_EQ(m.hidden[j].present, n.hidden[j].present);
        EXPECT_EQ(m.hidden[j].v1, n.hidden[j].v1);
        EXPECT_EQ(m.hidden[j].w2, n.hidden[j].w2);
      }
    }
  }
  for (unsigned code = 0; code <= kFieldMax; ++code) {
    EXPECT_EQ(encode_linear(decode_linear(code, 0.1, 15.0), 0.1, 15.0), code);
    EXPECT_EQ(encode_linear(decode_linear(code, -1.0, 1.0), -1.0, 1.0), code);
  }
  EXPECT_EQ(bits_from_string(bits_to_string(random_genome(3)), "x"), random_genome(3));
  EXPECT_THROW(decode_genome(BitString(849, 0)), std::invalid_argument);
  EXPECT_THROW(bits_from_string("0102", "x"), std::invalid_argument);
}

TEST(Genome, CanonicalFormIgnoresAbsentNeurons) {
  BitString g = random_genome(9);
  g[presence_bit(2)] = 0;
  g[presence_bit(3)] = 1;
  BitString h = g;
  h[weight_bit(2, 1) + 4] ^= 1u;  // absent neuron: same function
  EXPECT_EQ(canonical_genome(g), canonical_genome(h));
  h[weight_bit(3, 1) + 4] ^= 1u;  // present neuron: a different one
  EXPECT_NE(canonical_genome(g), canonical_genome(h));
}

Network hand_network() {
  Network n;
  n.c = {1.0, 2.0, 0.5};
  n.hidden[0] = {true, 0.5, 1.0, 1.0, 0.25};
  n.hidden[3] = {true, 1.0, 0.0, 0.5, 1.0};
  n.hidden[7] = {false, 1.0, 1.0, 1.0, 1.0};  // absent: no effect
  return n;
}

TEST(Network, ForwardPassMatchesAHandComputation) {
  // y = tanh(1 * (0.5, 1)) = (0.462117, 0.761594); h0 = tanh(2 (0.5 y1 + y2)) = tanh(1.985305);
  // h3 = tanh(2 y1); o1 = tanh(0.5 (h0 + 0.5 h3)), o2 = tanh(0.5 (0.25 h0 + h3)).
  const auto o = hand_network().forward(0.5, 1.0);
  EXPECT_NEAR(o[0], 0.5806620039838372, 1e-12);
  EXPECT_NEAR(o[1], 0.4496958956950267, 1e-12);
  Network empty;
  EXPECT_EQ(empty.forward(1.0, 1.0)[0], 0.0);
}

TEST(Network, EncodingIsMirrorSymmetricAndTurnsAway) {
  const Params p = preset_params(Preset::safe);
  const double D = closeness_range_m(p);
  EXPECT_DOUBLE_EQ(D, p.d_min_m + 2.0 * p.v_max * p.horizon_s);
  const NnInputs left = encode_inputs(D / 4.0, deg_to_rad(30.0), p);
  const NnInputs right = encode_inputs(D / 4.0, deg_to_rad(-30.0), p);
  EXPECT_DOUBLE_EQ(left.closeness, 0.75);
  EXPECT_DOUBLE_EQ(left.frontness, 1.0 - 30.0 / 90.0);
  EXPECT_EQ(left.frontness, right.frontness);
  EXPECT_EQ(left.turn_sign, -1.0);  // obstacle on the left: turn clockwise
  EXPECT_EQ(right.turn_sign, 1.0);
  EXPECT_EQ(encode_inputs(0.0, 0.0, p).turn_sign, -1.0);  // dead ahead: keep right
  EXPECT_EQ(encode_inputs(2.0 * D, deg_to_rad(120.0), p).closeness, 0.0);
  EXPECT_EQ(encode_inputs(2.0 * D, deg_to_rad(120.0), p).frontness, 0.0);

  const Network n = hand_network();
  const PlanCommand l = network_decision(n, D / 4.0, deg_to_rad(30.0), p);
  const PlanCommand r = network_decision(n, D / 4.0, deg_to_rad(-30.0), p);
  EXPECT_LT(l.deviation_rad, 0.0);
  EXPECT_EQ(r.deviation_rad, -l.deviation_rad);
  EXPECT_EQ(r.accel, l.accel);
  // Closer and more frontal: larger deviation, smaller acceleration.
  const PlanCommand nearer = network_decision(n, D / 8.0, deg_to_rad(10.0), p);
  EXPECT_GT(std::abs(nearer.deviation_rad), std::abs(l.deviation_rad));
  EXPECT_LT(nearer.accel, l.accel);
}

TEST(Network, OutputMaps) {
  const Params p = preset_params(Preset::paper);
  const PlanCommand zero = decode_outputs({0.0, 0.0}, -1.0, p);
  EXPECT_EQ(zero.deviation_rad, 0.0);
  EXPECT_EQ(zero.accel, p.a_max);
  const PlanCommand full = decode_outputs({1.0, 1.0}, 1.0, p);
  EXPECT_DOUBLE_EQ(full.deviation_rad, p.theta_max_rad());
  EXPECT_DOUBLE_EQ(full.accel, p.a_min);
  const PlanCommand half = decode_outputs({0.5, 0.5}, -1.0, p);
  EXPECT_DOUBLE_EQ(half.deviation_rad, -0.5 * p.theta_max_rad());
  EXPECT_DOUBLE_EQ(half.accel, 0.5 * (p.a_min + p.a_max));
  // Signed weights may give negative outputs: turn towards the obstacle side, accel capped.
  const PlanCommand neg = decode_outputs({-0.5, -0.5}, -1.0, p);
  EXPECT_DOUBLE_EQ(neg.deviation_rad, 0.5 * p.theta_max_rad());
  EXPECT_EQ(neg.accel, p.a_max);
}

NetworkFile sample_file() {
  TrainingRecord t;
  t.options.ga.generations = 3;
  t.options.ga.population = 10;
  t.options.scenes = 2;
  t.best_fitness = 1.25;
  t.command = "multinav train --generations 3";
  BitString g = random_genome(11);
  g[presence_bit(0)] = 1;
  return make_network_file(g, WeightRange::unit, t);
}

TEST(NetworkFile, RoundTripsByteForByte) {
  const NetworkFile f = sample_file();
  const std::string text = format_network_file(f);
  const NetworkFile g = parse_network_file(text, "x.json");
  EXPECT_EQ(g.genome, f.genome);
  EXPECT_EQ(g.training.best_fitness, 1.25);
  EXPECT_EQ(g.training.command, f.training.command);
  EXPECT_EQ(format_network_file(g), text);
}

// Applies `edit` to the sample file's JSON and expects a rejection mentioning `field`.
void expect_rejected(const std::function<void(nlohmann::json&)>& edit, const std::string& field) {
  nlohmann::json j = nlohmann::json::parse(format_network_file(sample_file()));
  edit(j);
  try {
    parse_network_file(j.dump(), "bad-net.json");
    ADD_FAILURE() << "accepted a file with a bad " << field;
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("bad-net.json"), std::string::npos) << msg;
    EXPECT_NE(msg.find(field), std::string::npos) << msg;
  }
}

TEST(NetworkFile, RejectsBadFiles) {
  using J = nlohmann::json;
  expect_rejected([](J& j) { j["format"] = "multinav-net/2"; }, "format");
  expect_rejected([](J& j) { j.erase("genome"); }, "genome");
  expect_rejected([](J& j) { j["genome"] = j["genome"].get<std::string>().substr(1); }, "genome");
  expect_rejected(
      [](J& j) {
        std::string g = j["genome"];
        g[5] = '2';
        j["genome"] = g;
      },
      "genome");
  expect_rejected([](J& j) { j["genome"] = 5; }, "genome");
  expect_rejected([](J& j) { j["constants"]["c2"] = "big"; }, "constants.c2");
  expect_rejected([](J& j) { j["constants"]["c1"] = 20.0; }, "constants.c1");
  expect_rejected([](J& j) { j["constants"]["c3"] = j["constants"]["c3"].get<double>() + 0.01; },
                  "constants.c3");
  expect_rejected([](J& j) { j["hidden"][0]["v1"] = 1.5; }, "hidden[0].v1");
  expect_rejected(
      [](J& j) { j["hidden"][0]["w2"] = 1.0 - j["hidden"][0]["w2"].get<double>() + 0.3; },
      "hidden[0].w2");
  expect_rejected([](J& j) { j["hidden"].erase(j["hidden"].size() - 1); }, "hidden");
  expect_rejected([](J& j) { j["hidden"].push_back(j["hidden"][0]); }, "hidden[");
  expect_rejected(
      [](J& j) {
        std::string g = j["genome"];
        const int k = j["hidden"][0]["neuron"];
        g[presence_bit(k)] = '0';
        j["genome"] = g;
      },
      "hidden[0].neuron");
  expect_rejected([](J& j) { j["weight_range"] = "0..2"; }, "weight_range");
  expect_rejected([](J& j) { j["extra"] = 1; }, "extra");
  expect_rejected([](J& j) { j["training"]["fitness"] = "luck"; }, "training.fitness");
  expect_rejected([](J& j) { j["training"]["population"] = 1; }, "training.population");
  expect_rejected([](J& j) { j["training"]["seed"] = -3; }, "training.seed");
  expect_rejected([](J& j) { j["training"].erase("command"); }, "training.command");
  EXPECT_THROW(parse_network_file("{\"format\": ", "x"), std::invalid_argument);
  EXPECT_THROW(parse_network_file("[]", "x"), std::invalid_argument);
  EXPECT_THROW(load_network_file("/nonexistent/dir/net.json"), std::invalid_argument);
}

TEST(NnPlanner, PlansWithItsNetwork) {
  const Network n = hand_network();
  const NnPlanner planner(n);
  const Params p = preset_params(Preset::safe);
  std::vector<RobotView> robots(2);
  robots[1].state.p = Vec2(3, 1);
  const PlanRequest req{p, robots, 0, 1, 3.16, deg_to_rad(18.0), {}, 0, {}};
  const PlanCommand c = planner.plan(req);
  const PlanCommand e = network_decision(n, 3.16, deg_to_rad(18.0), p);
  EXPECT_EQ(c.deviation_rad, e.deviation_rad);
  EXPECT_EQ(c.accel, e.accel);
  EXPECT_EQ(planner.name(), "nn");
}

TEST(NnPlanner, ShippedNetworkIsEmbeddedAndValid) {
  std::ifstream in(std::string(MULTINAV_SOURCE_DIR) + "/planners/networks/default.json",
                   std::ios::binary);
  if (!in) GTEST_SKIP() << "no shipped network in this tree";
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(std::string(default_network_text()), ss.str());
  const NetworkFile f = parse_network_file(ss.str(), "default.json");
  EXPECT_GE(f.net.hidden_count(), 3);
  EXPECT_EQ(f.training.options.preset, Preset::safe);
  EXPECT_NO_THROW(make_nn_planner(PlannerConfig{}));
  EXPECT_EQ(make_planner("nn")->name(), "nn");
  EXPECT_EQ(default_planner_name(), "nn");
}

TEST(NnPlanner, BadNetPathIsReported) {
  PlannerConfig config;
  config.net_path = "/nonexistent/net.json";
  try {
    make_nn_planner(config);
    ADD_FAILURE() << "accepted a missing network file";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/net.json"), std::string::npos);
  }
}

}  // namespace
}  // namespace multinav
