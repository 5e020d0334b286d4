// Weight files (.arbnn). Beyond "no crash": damage is an NnError, never
// another failure (a declared architecture the bytes cannot hold is refused
// before anything that size is allocated), and a net that loads writes out
// to bytes that load to the same net.
#include <cstdint>
#include <string>

#include "nn/weight_file.h"
#include "tests/fuzz/check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace arbor;
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  nn::LoadedNet loaded;
  try {
    loaded = nn::parse_net(bytes, "fuzz.arbnn");
  } catch (const nn::NnError&) {
    return 0;
  }
  const std::string written = nn::serialize_net(*loaded.net, loaded.tag);
  const nn::LoadedNet again = nn::parse_net(written, "rewritten.arbnn");
  arbor::fuzz::require(again.tag == loaded.tag && again.net->config() == loaded.net->config(),
                       "the architecture changed on a round trip");
  for (std::size_t i = 0; i < loaded.net->tensors().size(); ++i)
    arbor::fuzz::require(again.net->tensors()[i].value == loaded.net->tensors()[i].value,
                         "tensor " + loaded.net->tensors()[i].name + " changed on a round trip");
  return 0;
}
