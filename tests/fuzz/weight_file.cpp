// Weight files (.arbnn), each input as it is and with its size field and
// checksum made right. Beyond "no crash": damage is an NnError, never
// another failure (a declared architecture the bytes cannot hold is refused
// before anything that size is allocated), and a net that loads writes out
// to bytes that load to the same net.
#include <cstdint>
#include <string>

#include "nn/weight_file.h"
#include "tests/fuzz/check.h"

namespace {

std::uint32_t crc32(const std::string& bytes) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (const char ch : bytes) {
    c ^= static_cast<unsigned char>(ch);
    for (int k = 0; k < 8; ++k) c = c & 1 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
  }
  return c ^ 0xFFFFFFFFu;
}

// The input with its size field and checksum made right, so that mutations
// reach the parser behind them instead of stopping at the checksum.
std::string resealed(std::string bytes) {
  if (bytes.size() < 24) return bytes;
  const std::uint64_t size = bytes.size();
  for (int i = 0; i < 8; ++i) bytes[12 + i] = static_cast<char>((size >> (8 * i)) & 0xFF);
  const std::uint32_t c = crc32(bytes.substr(0, bytes.size() - 4));
  for (int i = 0; i < 4; ++i)
    bytes[bytes.size() - 4 + i] = static_cast<char>((c >> (8 * i)) & 0xFF);
  return bytes;
}

void check(const std::string& bytes) {
  using namespace arbor;
  nn::LoadedNet loaded;
  try {
    loaded = nn::parse_net(bytes, "fuzz.arbnn");
  } catch (const nn::NnError&) {
    return;
  }
  const std::string written = nn::serialize_net(*loaded.net, loaded.tag);
  const nn::LoadedNet again = nn::parse_net(written, "rewritten.arbnn");
  arbor::fuzz::require(again.tag == loaded.tag && again.net->config() == loaded.net->config(),
                       "the architecture changed on a round trip");
  for (std::size_t i = 0; i < loaded.net->tensors().size(); ++i)
    arbor::fuzz::require(again.net->tensors()[i].value == loaded.net->tensors()[i].value,
                         "tensor " + loaded.net->tensors()[i].name + " changed on a round trip");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  check(bytes);
  check(resealed(bytes));
  return 0;
}
