// The weight file: exact round trips (weights, outputs, optimizer state so
// that training resumes bit for bit), and clear errors for every kind of
// damage, including a mutation sweep that the sanitizer build runs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/rng.h"
#include "nn/inference.h"
#include "nn/training.h"
#include "nn/weight_file.h"
#include "tests/support/process.h"

namespace arbor::nn {
namespace {

NetConfig small_config() {
  NetConfig c;
  c.input_planes = 4;
  c.height = 5;
  c.width = 5;
  c.num_actions = 26;
  c.blocks = 2;
  c.channels = 8;
  c.value_hidden = 16;
  return c;
}

TrainingBatch random_batch(const NetConfig& c, int n, Rng& rng) {
  TrainingBatch b;
  b.resize(c, n, false);
  for (float& v : b.inputs) v = static_cast<float>(rng.uniform(2));
  for (int s = 0; s < n; ++s) {
    b.policy[static_cast<std::size_t>(s) * c.num_actions +
             rng.uniform(static_cast<std::uint32_t>(c.num_actions))] = 1;
    b.value[s] = rng.uniform(2) ? 1.0f : -1.0f;
  }
  return b;
}

std::string expect_error(const std::string& bytes) {
  try {
    parse_net(bytes, "net.arbnn");
  } catch (const NnError& e) {
    return e.what();
  }
  ADD_FAILURE() << "damaged file was accepted";
  return "";
}

// Rewrites the size field and the checksum, so the parser itself meets the damage.
std::string reseal(std::string bytes) {
  const std::uint64_t size = bytes.size();
  for (int i = 0; i < 8; ++i) bytes[12 + i] = static_cast<char>((size >> (8 * i)) & 0xFF);
  // The CRC is recomputed by serializing nothing: borrow parse's rule.
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i + 4 < bytes.size(); ++i) {
    c ^= static_cast<unsigned char>(bytes[i]);
    for (int k = 0; k < 8; ++k) c = c & 1 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
  }
  c ^= 0xFFFFFFFFu;
  for (int i = 0; i < 4; ++i)
    bytes[bytes.size() - 4 + i] = static_cast<char>((c >> (8 * i)) & 0xFF);
  return bytes;
}

TEST(WeightFile, RoundTripKeepsEveryBitAndTheOutputs) {
  const NetConfig c = small_config();
  Rng rng(3);
  PolicyValueNet<float> net(c);
  net.init(rng);
  testing::TempDir dir;
  const std::string path = dir.path() + "/net.arbnn";
  save_net(path, net, "test 5x5");
  const LoadedNet loaded = load_net(path);
  EXPECT_EQ(loaded.tag, "test 5x5");
  EXPECT_EQ(loaded.net->config(), c);
  EXPECT_FALSE(loaded.optimizer.has_value());
  for (std::size_t i = 0; i < net.tensors().size(); ++i)
    EXPECT_EQ(net.tensors()[i].value, loaded.net->tensors()[i].value) << net.tensors()[i].name;
  InferenceNet a(net, 4), b(*loaded.net, 4);
  const TrainingBatch batch = random_batch(c, 4, rng);
  std::vector<float> la(4 * 26), lb(4 * 26), va(4), vb(4);
  a.evaluate(batch.inputs.data(), 4, la.data(), va.data());
  b.evaluate(batch.inputs.data(), 4, lb.data(), vb.data());
  EXPECT_EQ(la, lb);
  EXPECT_EQ(va, vb);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
}

std::uint32_t u32_at(const std::string& bytes, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i)
    v |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + i])) << (8 * i);
  return v;
}

// Both nets' policy and value through the inference net, bit for bit, on
// the batch's three positions (of the small config's 26 actions).
void expect_same_play(const PolicyValueNet<float>& x, const PolicyValueNet<float>& y,
                      const TrainingBatch& batch) {
  InferenceNet a(x, 3), b(y, 3);
  std::vector<float> la(3 * 26), lb(3 * 26), va(3), vb(3);
  a.evaluate(batch.inputs.data(), 3, la.data(), va.data());
  b.evaluate(batch.inputs.data(), 3, lb.data(), vb.data());
  EXPECT_EQ(la, lb);
  EXPECT_EQ(va, vb);
}

TEST(WeightFile, AuxHeadsRoundTripAndNetsWithoutThemKeepTheOldLayout) {
  NetConfig c = small_config();
  Rng rng(8);
  PolicyValueNet<float> plain(c);
  plain.init(rng);
  // The architecture's field count follows the 20-byte fixed header.
  const std::string old_layout = serialize_net(plain, "test 5x5");
  EXPECT_EQ(u32_at(old_layout, 20), 9u);
  EXPECT_EQ(parse_net(old_layout, "old.arbnn").net->config().aux_heads, 0);

  const auto net = with_aux_heads(plain, rng);
  const std::string bytes = serialize_net(*net, "test 5x5");
  EXPECT_EQ(u32_at(bytes, 20), 10u);
  const LoadedNet loaded = parse_net(bytes, "aux.arbnn");
  EXPECT_EQ(loaded.net->config().aux_heads, 1);
  ASSERT_EQ(loaded.net->tensors().size(), net->tensors().size());
  for (std::size_t i = 0; i < net->tensors().size(); ++i) {
    EXPECT_EQ(net->tensors()[i].name, loaded.net->tensors()[i].name);
    EXPECT_EQ(net->tensors()[i].value, loaded.net->tensors()[i].value);
  }
  const TrainingBatch batch = random_batch(c, 3, rng);
  std::vector<float> l(3 * 26), v(3), o1(75), s1(3), o2(75), s2(3);
  net->forward(batch.inputs, 3, l, v, false, {o1, s1});
  loaded.net->forward(batch.inputs, 3, l, v, false, {o2, s2});
  EXPECT_EQ(o1, o2);
  EXPECT_EQ(s1, s2);
  // Play reads the policy and value of either file alike.
  expect_same_play(plain, *loaded.net, batch);

  // An aux_heads field this build does not know is refused by name.
  std::string bad = bytes;
  const std::size_t field = 24 + 9 * 4;
  bad[field] = 2;
  EXPECT_NE(expect_error(reseal(bad)).find("aux_heads 2 is out of range"), std::string::npos)
      << expect_error(reseal(bad));
}

TEST(WeightFile, GlobalPoolingRoundTripsAndAClaimBeyondTheTowerIsRefused) {
  NetConfig c = small_config();
  Rng rng(9);
  c.global_pool_every = 1;
  PolicyValueNet<float> net(c);
  net.init(rng);  // pooling maps drawn, not zero: the outputs depend on them
  const std::string bytes = serialize_net(net, "test 5x5");
  EXPECT_EQ(u32_at(bytes, 20), 11u);
  const LoadedNet loaded = parse_net(bytes, "pool.arbnn");
  EXPECT_EQ(loaded.net->config(), c);
  const TrainingBatch batch = random_batch(c, 3, rng);
  expect_same_play(net, *loaded.net, batch);

  // The period is the eleventh field; one longer than the tower is refused.
  std::string bad = bytes;
  bad[24 + 10 * 4] = static_cast<char>(c.blocks + 1);
  EXPECT_NE(expect_error(reseal(bad)).find("global_pool_every"), std::string::npos)
      << expect_error(reseal(bad));
}

TEST(WeightFile, AGrownNetContinuesItsOptimizerOnTheOldWeightsAndStartsTheNewAtZero) {
  const NetConfig c = small_config();
  Rng rng(10);
  PolicyValueNet<float> net(c);
  net.init(rng);
  OptimizerConfig oc;
  oc.kind = OptimizerKind::kAdam;
  Optimizer opt(oc, net);
  const TrainingBatch batch = random_batch(c, 4, rng);
  for (int i = 0; i < 3; ++i) train_step(net, opt, batch, 1e-4);
  const LoadedNet loaded = parse_net(serialize_net(net, "test 5x5", &opt), "trained.arbnn");
  const auto wider = with_input_planes(*loaded.net, c.input_planes + 3);
  const auto grown = with_global_pooling(*wider, 1);
  const Optimizer carried = loaded.restore_optimizer_for(*grown);
  EXPECT_EQ(carried.steps(), opt.steps());
  // Slots follow the trainable tensors in order, two moments each.
  std::size_t old_slot = 0, slot = 0;
  for (const auto& t : grown->tensors()) {
    if (!t.trainable()) continue;
    for (int m = 0; m < 2; ++m, ++slot) {
      const auto& moment = carried.state()[slot];
      if (t.name.ends_with(".gpool.weight")) {
        for (float v : moment) ASSERT_EQ(v, 0.0f) << t.name;
        continue;
      }
      const auto& before = opt.state()[old_slot + m];
      if (t.name == "stem.conv.weight") {
        // [out][in][3][3]: the old planes' moments first in each row, zero after.
        const std::size_t in = static_cast<std::size_t>(c.input_planes) * 9, out = in + 27;
        for (int o = 0; o < c.channels; ++o)
          for (std::size_t k = 0; k < out; ++k)
            ASSERT_EQ(moment[o * out + k], k < in ? before[o * in + k] : 0.0f) << o << " " << k;
      } else {
        ASSERT_EQ(moment, before) << t.name;
      }
    }
    if (!t.name.ends_with(".gpool.weight")) old_slot += 2;
  }
  EXPECT_EQ(old_slot, opt.state().size());
  EXPECT_EQ(slot, carried.state().size());
  // A net that did not grow from this one is refused by name.
  NetConfig other = c;
  other.channels = 4;
  PolicyValueNet<float> stranger(other);
  EXPECT_THROW(loaded.restore_optimizer_for(stranger), NnError);
}

TEST(WeightFile, OptimizerStateResumesTrainingExactly) {
  const NetConfig c = small_config();
  for (const OptimizerKind kind : {OptimizerKind::kSgd, OptimizerKind::kAdam}) {
    OptimizerConfig oc;
    oc.kind = kind;
    oc.lr.base = kind == OptimizerKind::kAdam ? 1e-3 : 0.05;
    Rng rng(11);
    PolicyValueNet<float> straight(c);
    straight.init(rng);
    std::vector<TrainingBatch> batches;
    for (int i = 0; i < 6; ++i) batches.push_back(random_batch(c, 8, rng));
    const std::string start = serialize_net(straight, "t");
    Optimizer opt(oc, straight);
    for (int i = 0; i < 6; ++i) train_step(straight, opt, batches[i], 1e-4);

    LoadedNet resumed = parse_net(start, "start");
    Optimizer first(oc, *resumed.net);
    for (int i = 0; i < 3; ++i) train_step(*resumed.net, first, batches[i], 1e-4);
    LoadedNet middle = parse_net(serialize_net(*resumed.net, "t", &first), "middle");
    ASSERT_TRUE(middle.optimizer.has_value());
    Optimizer second = middle.restore_optimizer(oc);
    EXPECT_EQ(second.steps(), 3);
    for (int i = 3; i < 6; ++i) train_step(*middle.net, second, batches[i], 1e-4);
    for (std::size_t i = 0; i < straight.tensors().size(); ++i)
      ASSERT_EQ(straight.tensors()[i].value, middle.net->tensors()[i].value)
          << straight.tensors()[i].name;
    OptimizerConfig other = oc;
    other.kind = kind == OptimizerKind::kAdam ? OptimizerKind::kSgd : OptimizerKind::kAdam;
    EXPECT_THROW(middle.restore_optimizer(other), NnError);
  }
}

TEST(WeightFile, DamageIsReportedByName) {
  const NetConfig c = small_config();
  Rng rng(5);
  PolicyValueNet<float> net(c);
  net.init(rng);
  const std::string good = serialize_net(net, "test 5x5");

  EXPECT_NE(expect_error("hello world, not weights").find("not an Arbor weight file"),
            std::string::npos);
  EXPECT_NE(expect_error(good.substr(0, good.size() / 2)).find("truncated"), std::string::npos);
  EXPECT_NE(expect_error(good.substr(0, 10)).find("truncated"), std::string::npos);
  std::string flipped = good;
  flipped[good.size() / 2] ^= 0x10;
  EXPECT_NE(expect_error(flipped).find("checksum mismatch"), std::string::npos);
  std::string version = good;
  version[8] = 7;
  EXPECT_NE(expect_error(reseal(version)).find("version 7 is not supported"), std::string::npos);
  std::string longer = good + "xx";
  EXPECT_NE(expect_error(longer).find("damaged"), std::string::npos);
  // A net of another architecture: the tensor list no longer matches.
  std::string channels = good;
  channels[24 + 5 * 4] = 7;  // channels field: 8 -> 7
  EXPECT_NE(expect_error(reseal(channels)).find("where the architecture expects"),
            std::string::npos);
  // A damaged field that declares a net far larger than the file (64 blocks
  // of 776 channels, gigabytes) is refused before anything is allocated.
  std::string huge = good;
  huge[24 + 4 * 4] = 64;     // blocks
  huge[24 + 5 * 4 + 1] = 3;  // channels: 8 -> 776
  EXPECT_NE(expect_error(reseal(huge)).find("bytes of weights, the file has"), std::string::npos)
      << expect_error(reseal(huge));
  // A non-finite weight.
  std::string nan = good;
  const std::size_t last_float = good.size() - 4 - 4 - 4;  // before optimizer flag and CRC
  nan[last_float + 3] = static_cast<char>(0x7F);
  nan[last_float + 2] = static_cast<char>(0xC0);
  EXPECT_NE(expect_error(reseal(nan)).find("non-finite"), std::string::npos);
}

TEST(WeightFile, WrongGameOrShapeIsRefused) {
  const NetConfig c = small_config();
  PolicyValueNet<float> net(c);
  const LoadedNet loaded = parse_net(serialize_net(net, "go 5x5 4"), "net");
  EXPECT_NO_THROW(check_compatible(loaded, "net", 4, 5, 5, 26, "go 5x5 4"));
  try {
    check_compatible(loaded, "net", 4, 5, 5, 26, "gomoku 5x5 4");
    ADD_FAILURE();
  } catch (const NnError& e) {
    EXPECT_NE(std::string(e.what()).find("trained for 'go 5x5 4', not for 'gomoku 5x5 4'"),
              std::string::npos);
  }
  EXPECT_THROW(check_compatible(loaded, "net", 17, 5, 5, 26, "go 5x5 4"), NnError);
  EXPECT_THROW(check_compatible(loaded, "net", 4, 9, 9, 82, "go 5x5 4"), NnError);
}

TEST(WeightFile, MissingFileIsAClearError) {
  try {
    load_net("/nonexistent/dir/net.arbnn");
    ADD_FAILURE();
  } catch (const NnError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/net.arbnn: cannot open"),
              std::string::npos);
  }
}

// Every truncation, and byte flips at many offsets both raw (caught by the
// checksum) and resealed (so the parser's own bounds checks meet them):
// each gives an NnError or a valid net, never a crash or an out-of-bounds
// read (the sanitizer build runs this).
TEST(WeightFile, MutationSweepNeverCrashes) {
  NetConfig c = small_config();
  c.blocks = 1;
  c.channels = 2;
  c.value_hidden = 2;
  PolicyValueNet<float> net(c);
  Rng rng(9);
  net.init(rng);
  Optimizer opt(OptimizerConfig{}, net);
  const std::string good = serialize_net(net, "t", &opt);
  int errors = 0, loads = 0;
  for (std::size_t n = 0; n < good.size(); n += 1 + n / 64) {
    EXPECT_THROW(parse_net(good.substr(0, n), "cut"), NnError) << n;
  }
  for (std::size_t pos = 0; pos + 4 < good.size(); pos += 3) {
    for (const unsigned char bits : {0x01, 0x80, 0xFF}) {
      std::string bad = good;
      bad[pos] = static_cast<char>(bad[pos] ^ bits);
      EXPECT_THROW(parse_net(bad, "flip"), NnError) << pos;
      try {
        parse_net(reseal(bad), "resealed");
        ++loads;
      } catch (const NnError&) {
        ++errors;
      }
    }
  }
  EXPECT_GT(errors, 100);  // header, names, shapes and sizes are all checked
  EXPECT_GT(loads, 100);   // a flipped finite weight is still a valid file
}

}  // namespace
}  // namespace arbor::nn
