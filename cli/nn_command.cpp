// `arbor nn`: weight files from the command line.
//   arbor nn init --out F [--preset P --planes N --size S --actions A --seed X --tag T]
//   arbor nn info F
//   arbor nn eval --model F --inputs IN --out OUT
// eval reads float32 little-endian positions [n][planes][size][size] and
// writes, per position, the logits then the value (float32): the way an
// outside implementation checks that it computes the same function.
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>

#include "cli/command.h"
#include "cli/options.h"
#include "core/rng.h"
#include "nn/inference.h"
#include "nn/weight_file.h"

namespace arbor::cli {
namespace {

struct InitConfig {
  std::string out;
  std::string preset = "small";
  int planes = 17, size = 9, actions = 0;
  std::int64_t seed = 1;
  std::string tag = "generic";
  bool random_statistics = false;
};

int run_init(const InitConfig& cfg) {
  if (cfg.out.empty()) throw ConfigError("out: a file name is required");
  nn::NetConfig c;
  c.input_planes = cfg.planes;
  c.height = c.width = cfg.size;
  c.num_actions = cfg.actions > 0 ? cfg.actions : cfg.size * cfg.size + 1;
  c = nn::with_preset(c, cfg.preset);
  Rng rng(static_cast<std::uint64_t>(cfg.seed));
  nn::PolicyValueNet<float> net(c);
  net.init(rng);
  if (cfg.random_statistics) {
    // BatchNorm away from the identity, so that a comparison of two
    // implementations exercises it: random affine parameters, and running
    // statistics taken from random positions (which keeps activations of a
    // realistic size, as in a trained net).
    for (auto& t : net.tensors()) {
      if (t.name.ends_with(".gamma"))
        for (float& v : t.value) v = static_cast<float>(0.5 + rng.uniform_double());
      if (t.name.ends_with(".beta"))
        for (float& v : t.value) v = static_cast<float>(rng.uniform_double() - 0.5);
    }
    net.weights_changed();
    const int n = 32;
    std::vector<float> in(static_cast<std::size_t>(n) * c.input_size());
    std::vector<float> logits(static_cast<std::size_t>(n) * c.num_actions), values(n);
    for (int round = 0; round < 40; ++round) {
      for (float& v : in) v = static_cast<float>(rng.uniform(2));
      net.forward(in, n, logits, values, true);
    }
  }
  nn::save_net(cfg.out, net, cfg.tag);
  std::printf("%s: %s, %zu parameters, tag '%s'\n", cfg.out.c_str(), nn::describe(c).c_str(),
              net.parameter_count(), cfg.tag.c_str());
  return 0;
}

int run_info(const std::string& path) {
  const nn::LoadedNet loaded = nn::load_net(path);
  const nn::NetConfig& c = loaded.net->config();
  std::printf(
      "file: %s\ntag: %s\narchitecture: %s\nblocks: %d\nchannels: %d\nplanes: %d\n"
      "board: %dx%d\nactions: %d\nvalue hidden: %d\nparameters: %zu\n",
      path.c_str(), loaded.tag.c_str(), nn::describe(c).c_str(), c.blocks, c.channels,
      c.input_planes, c.height, c.width, c.num_actions, c.value_hidden,
      loaded.net->parameter_count());
  if (loaded.optimizer)
    std::printf("optimizer: %s, %ld steps\n", nn::to_string(loaded.optimizer->config.kind).c_str(),
                loaded.optimizer->steps);
  else
    std::printf("optimizer: none\n");
  return 0;
}

struct EvalConfig {
  std::string model, inputs, out;
};

int run_eval(const EvalConfig& cfg) {
  const nn::LoadedNet loaded = nn::load_net(cfg.model);
  const nn::NetConfig& c = loaded.net->config();
  std::ifstream in(cfg.inputs, std::ios::binary);
  if (!in) throw ConfigError("inputs: cannot open '" + cfg.inputs + "'");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t per = static_cast<std::size_t>(c.input_size()) * 4;
  if (bytes.empty() || bytes.size() % per != 0)
    throw ConfigError("inputs: " + std::to_string(bytes.size()) +
                      " bytes is not a whole number of " + std::to_string(per) + "-byte positions");
  const int n = static_cast<int>(bytes.size() / per);
  std::vector<float> x(bytes.size() / 4);
  std::memcpy(x.data(), bytes.data(), bytes.size());
  nn::InferenceNet inf(*loaded.net, std::min(n, 64));
  std::vector<float> logits(static_cast<std::size_t>(n) * c.num_actions), values(n);
  inf.evaluate(x.data(), n, logits.data(), values.data());
  std::ofstream out(cfg.out, std::ios::binary | std::ios::trunc);
  if (!out) throw ConfigError("out: cannot write '" + cfg.out + "'");
  for (int s = 0; s < n; ++s) {
    out.write(
        reinterpret_cast<const char*>(logits.data() + static_cast<std::size_t>(s) * c.num_actions),
        static_cast<std::streamsize>(c.num_actions * sizeof(float)));
    out.write(reinterpret_cast<const char*>(&values[s]), sizeof(float));
  }
  std::printf("%d positions evaluated\n", n);
  return 0;
}

}  // namespace

Command add_nn_command(CLI::App& parent) {
  CLI::App* app = add_subcommand(parent, "nn", "Create, inspect and evaluate weight files");
  require_subcommands(*app, 1, 1);
  CLI::App* init = add_subcommand(*app, "init", "Write a freshly initialised network");
  auto icfg = std::make_shared<InitConfig>();
  auto iopt = std::make_shared<Options>(*init);
  iopt->add("out", &icfg->out, "Weight file to write");
  iopt->add("preset", &icfg->preset, "Net preset", {"tiny", "small", "medium"});
  iopt->add("planes", &icfg->planes, "Input planes", 1, 1024);
  iopt->add("size", &icfg->size, "Board size", 1, 64);
  iopt->add("actions", &icfg->actions, "Actions (0: size * size + 1)", 0, 65536);
  iopt->add("seed", &icfg->seed, "Seed of the weights", 0,
            std::numeric_limits<std::int64_t>::max());
  iopt->add("tag", &icfg->tag, "What the planes mean (checked when the net is loaded for a game)");
  iopt->add("random-statistics", &icfg->random_statistics,
            "Random BatchNorm statistics (for comparing implementations)");
  CLI::App* info = add_subcommand(*app, "info", "Print a weight file's architecture");
  auto info_path = std::make_shared<std::string>();
  add_positional(*info, "file", info_path.get(), "Weight file");
  CLI::App* eval = add_subcommand(*app, "eval", "Run a net on raw float32 planes");
  auto ecfg = std::make_shared<EvalConfig>();
  auto eopt = std::make_shared<Options>(*eval);
  eopt->add("model", &ecfg->model, "Weight file");
  eopt->add("inputs", &ecfg->inputs, "float32 planes, [n][planes][size][size]");
  eopt->add("out", &ecfg->out, "Output: per position the logits, then the value (float32)");
  return {app, [=] {
            try {
              if (was_given(*init)) {
                iopt->resolve();
                if (iopt->print_config_if_requested()) return 0;
                return run_init(*icfg);
              }
              if (was_given(*info)) return run_info(*info_path);
              eopt->resolve();
              if (eopt->print_config_if_requested()) return 0;
              return run_eval(*ecfg);
            } catch (const nn::NnError& e) {
              std::fprintf(stderr, "arbor nn: error: %s\n", e.what());
              return 1;
            }
          }};
}

}  // namespace arbor::cli
