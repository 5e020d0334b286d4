#include "nn/weight_file.h"

#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace arbor::nn {
namespace {

constexpr char kMagic[8] = {'A', 'R', 'B', 'O', 'R', 'N', 'N', '\0'};
constexpr std::size_t kFixedHeader = 8 + 4 + 8;  // magic, version, size

std::uint32_t crc32(const unsigned char* data, std::size_t n) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = c & 1 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) c = table[(c ^ data[i]) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

class Writer {
 public:
  void bytes(const void* p, std::size_t n) { out_.append(static_cast<const char*>(p), n); }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out_.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
  }
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) out_.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
  }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
  void floats(const Buffer<float>& v) {
    for (float f : v) u32(std::bit_cast<std::uint32_t>(f));
  }
  void str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    bytes(s.data(), s.size());
  }
  std::string& data() { return out_; }

 private:
  std::string out_;
};

class Reader {
 public:
  Reader(const std::string& data, std::size_t end, const std::string& source)
      : data_(data), end_(end), source_(source) {}

  [[noreturn]] void fail(const std::string& what) const {
    std::ostringstream os;
    os << source_ << ": " << what << " (at byte " << pos_ << ")";
    throw NnError(os.str());
  }
  void need(std::size_t n, const char* what) const {
    if (n > end_ - pos_) fail(std::string("unexpected end of data reading ") + what);
  }
  std::uint32_t u32(const char* what) {
    need(4, what);
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i)
      v |= static_cast<std::uint32_t>(static_cast<unsigned char>(data_[pos_ + i])) << (8 * i);
    pos_ += 4;
    return v;
  }
  std::uint64_t u64(const char* what) {
    need(8, what);
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i)
      v |= static_cast<std::uint64_t>(static_cast<unsigned char>(data_[pos_ + i])) << (8 * i);
    pos_ += 8;
    return v;
  }
  double f64(const char* what) { return std::bit_cast<double>(u64(what)); }
  std::string str(const char* what, std::size_t max_length) {
    const std::uint32_t n = u32(what);
    if (n > max_length)
      fail(std::string(what) + " is " + std::to_string(n) + " bytes long, more than " +
           std::to_string(max_length));
    need(n, what);
    std::string s = data_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  void floats(Buffer<float>& out, const std::string& what) {
    need(out.size() * 4, what.c_str());
    for (float& f : out) {
      f = std::bit_cast<float>(u32(what.c_str()));
      if (!std::isfinite(f)) fail(what + " holds a non-finite value");
    }
  }
  std::size_t pos() const { return pos_; }

 private:
  const std::string& data_;
  std::size_t end_;
  std::string source_;
  std::size_t pos_ = 0;
};

std::string shape_text(const std::vector<int>& shape) {
  std::string s = "[";
  for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? "," : "") + std::to_string(shape[i]);
  return s + "]";
}

int arch_field(Reader& r, const char* name) {
  const std::uint32_t v = r.u32(name);
  if (v > 1u << 20)
    r.fail(std::string("architecture field ") + name + " = " + std::to_string(v) +
           " is implausible");
  return static_cast<int>(v);
}

}  // namespace

std::string serialize_net(const PolicyValueNet<float>& net, const std::string& tag,
                          const Optimizer* optimizer) {
  const NetConfig& c = net.config();
  Writer w;
  w.bytes(kMagic, sizeof kMagic);
  w.u32(kWeightFormatVersion);
  w.u64(0);  // file size, patched below
  const int fields[] = {c.input_planes,    c.height,           c.width,
                        c.num_actions,     c.blocks,           c.channels,
                        c.policy_channels, c.value_channels,   c.value_hidden,
                        c.aux_heads,       c.global_pool_every};
  // Trailing fields that are zero are not written: a net without aux heads
  // or global pooling keeps the layout from before them, so that every
  // build reads it.
  const std::size_t count = c.global_pool_every ? 11 : c.aux_heads ? 10 : 9;
  w.u32(static_cast<std::uint32_t>(count));
  for (std::size_t i = 0; i < count; ++i) w.u32(static_cast<std::uint32_t>(fields[i]));
  w.str(tag);
  w.u32(static_cast<std::uint32_t>(net.tensors().size()));
  for (const Tensor<float>& t : net.tensors()) {
    w.str(t.name);
    w.u32(static_cast<std::uint32_t>(t.shape.size()));
    for (int d : t.shape) w.u32(static_cast<std::uint32_t>(d));
    w.floats(t.value);
  }
  w.u32(optimizer ? 1 : 0);
  if (optimizer) {
    const OptimizerConfig& oc = optimizer->config();
    w.u32(static_cast<std::uint32_t>(oc.kind));
    w.u64(static_cast<std::uint64_t>(optimizer->steps()));
    for (double v : {oc.lr.base, oc.momentum, oc.beta1, oc.beta2, oc.epsilon, oc.clip_norm})
      w.f64(v);
    w.u32(static_cast<std::uint32_t>(optimizer->moments_per_tensor()));
    for (const auto& m : optimizer->state()) {
      w.u64(m.size());
      w.floats(m);
    }
  }
  std::string& out = w.data();
  const std::uint64_t size = out.size() + 4;
  for (int i = 0; i < 8; ++i) out[12 + i] = static_cast<char>((size >> (8 * i)) & 0xFF);
  const std::uint32_t crc = crc32(reinterpret_cast<const unsigned char*>(out.data()), out.size());
  w.u32(crc);
  return out;
}

void save_net(const std::string& path, const PolicyValueNet<float>& net, const std::string& tag,
              const Optimizer* optimizer) {
  const std::string bytes = serialize_net(net, tag, optimizer);
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw NnError(path + ": cannot write (" + std::strerror(errno) + ")");
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    f.flush();
    if (!f) throw NnError(path + ": write failed (" + std::strerror(errno) + ")");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec)
    throw NnError(path + ": cannot rename the written file into place (" + ec.message() + ")");
}

LoadedNet load_net(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw NnError(path + ": cannot open (" + std::strerror(errno) + ")");
  std::ostringstream ss;
  ss << f.rdbuf();
  return parse_net(ss.str(), path);
}

LoadedNet parse_net(const std::string& bytes, const std::string& source) {
  if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    throw NnError(source + ": not an Arbor weight file (no ARBORNN magic)");
  if (bytes.size() < kFixedHeader + 4)
    throw NnError(source + ": truncated: " + std::to_string(bytes.size()) +
                  " bytes, too short for a header");
  Reader header(bytes, kFixedHeader, source);
  header.u32("magic0");
  header.u32("magic1");
  const std::uint32_t version = header.u32("format version");
  if (version != kWeightFormatVersion)
    throw NnError(source + ": weight format version " + std::to_string(version) +
                  " is not supported (this build reads version " +
                  std::to_string(kWeightFormatVersion) + ")");
  const std::uint64_t declared = header.u64("file size");
  if (declared != bytes.size()) {
    throw NnError(source +
                  (declared > bytes.size() ? ": truncated: the header declares "
                                           : ": damaged: the header declares ") +
                  std::to_string(declared) + " bytes, the file has " +
                  std::to_string(bytes.size()));
  }
  const std::size_t body = bytes.size() - 4;
  std::uint32_t stored = 0;
  for (int i = 0; i < 4; ++i)
    stored |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[body + i])) << (8 * i);
  if (crc32(reinterpret_cast<const unsigned char*>(bytes.data()), body) != stored)
    throw NnError(source + ": checksum mismatch: the file is damaged");

  Reader r(bytes, body, source);
  for (int i = 0; i < 5; ++i) r.u32("header");  // magic, version, size: checked above
  const std::uint32_t count = r.u32("architecture field count");
  if (count < 9 || count > 11)
    r.fail("the architecture has " + std::to_string(count) + " fields, expected 9 to 11");
  NetConfig c;
  c.input_planes = arch_field(r, "input_planes");
  c.height = arch_field(r, "height");
  c.width = arch_field(r, "width");
  c.num_actions = arch_field(r, "num_actions");
  c.blocks = arch_field(r, "blocks");
  c.channels = arch_field(r, "channels");
  c.policy_channels = arch_field(r, "policy_channels");
  c.value_channels = arch_field(r, "value_channels");
  c.value_hidden = arch_field(r, "value_hidden");
  if (count >= 10) c.aux_heads = arch_field(r, "aux_heads");
  if (count >= 11) c.global_pool_every = arch_field(r, "global_pool_every");
  try {
    validate(c);
  } catch (const NnError& e) {
    r.fail(std::string("invalid architecture: ") + e.what());
  }
  LoadedNet loaded;
  loaded.tag = r.str("tag", 1024);
  // The weights of the convolutions and the heads' fully connected layers
  // alone need this many bytes: a damaged field that declares a net larger
  // than the file is refused here, before a net that size is allocated.
  const double least =
      4.0 * (9.0 * c.channels * (c.input_planes + 2.0 * c.blocks * c.channels) +
             static_cast<double>(c.area()) * (1.0 * c.num_actions * c.policy_channels +
                                              1.0 * c.value_hidden * c.value_channels));
  if (least > static_cast<double>(body - r.pos()))
    r.fail("the architecture " + describe(c) + " needs at least " +
           std::to_string(static_cast<long long>(least)) + " bytes of weights, the file has " +
           std::to_string(body - r.pos()) + " left");
  auto net = std::make_unique<PolicyValueNet<float>>(c);
  const std::uint32_t tensors = r.u32("tensor count");
  if (tensors != net->tensors().size())
    r.fail("the file holds " + std::to_string(tensors) + " tensors, the architecture " +
           describe(c) + " has " + std::to_string(net->tensors().size()));
  for (Tensor<float>& t : net->tensors()) {
    const std::string name = r.str("tensor name", 256);
    const std::uint32_t rank = r.u32("tensor rank");
    if (rank > 8) r.fail("tensor '" + name + "' has rank " + std::to_string(rank));
    std::vector<int> shape;
    for (std::uint32_t k = 0; k < rank; ++k)
      shape.push_back(
          static_cast<int>(std::min<std::uint32_t>(r.u32("tensor dimension"), 1u << 30)));
    if (name != t.name || shape != t.shape)
      r.fail("found tensor '" + name + "' " + shape_text(shape) +
             " where the architecture expects '" + t.name + "' " + shape_text(t.shape));
    r.floats(t.value, "tensor '" + t.name + "'");
  }
  const std::uint32_t has_optimizer = r.u32("optimizer flag");
  if (has_optimizer > 1) r.fail("bad optimizer flag " + std::to_string(has_optimizer));
  if (has_optimizer) {
    SavedOptimizer so;
    const std::uint32_t kind = r.u32("optimizer kind");
    if (kind > 1) r.fail("unknown optimizer kind " + std::to_string(kind));
    so.config.kind = static_cast<OptimizerKind>(kind);
    const std::uint64_t steps = r.u64("optimizer steps");
    if (steps > (1ull << 50)) r.fail("implausible optimizer step count");
    so.steps = static_cast<long>(steps);
    so.config.lr.base = r.f64("learning rate");
    so.config.momentum = r.f64("momentum");
    so.config.beta1 = r.f64("beta1");
    so.config.beta2 = r.f64("beta2");
    so.config.epsilon = r.f64("epsilon");
    so.config.clip_norm = r.f64("clip norm");
    const std::uint32_t moments = r.u32("moments per tensor");
    if (moments != (so.config.kind == OptimizerKind::kAdam ? 2u : 1u))
      r.fail("the optimizer keeps " + std::to_string(moments) + " moments per tensor");
    for (const Tensor<float>& t : net->tensors()) {
      if (!t.trainable()) continue;
      for (std::uint32_t k = 0; k < moments; ++k) {
        const std::uint64_t n = r.u64("moment size");
        if (n != t.size())
          r.fail("optimizer moment of '" + t.name + "' has " + std::to_string(n) +
                 " values, expected " + std::to_string(t.size()));
        Buffer<float> m(t.size());
        r.floats(m, "optimizer moment of '" + t.name + "'");
        so.state.push_back(std::move(m));
      }
    }
    loaded.optimizer = std::move(so);
  }
  if (r.pos() != body) r.fail("unexpected bytes after the last section");
  net->weights_changed();
  loaded.net = std::move(net);
  return loaded;
}

Optimizer LoadedNet::restore_optimizer(const OptimizerConfig& config) const {
  if (!optimizer) throw NnError("the weight file carries no optimizer state");
  if (config.kind != optimizer->config.kind)
    throw NnError("the weight file carries " + to_string(optimizer->config.kind) +
                  " state; it cannot continue as " + to_string(config.kind));
  Optimizer opt(config, *net);
  opt.state() = optimizer->state;
  opt.set_steps(optimizer->steps);
  return opt;
}

Optimizer LoadedNet::restore_optimizer_for(const PolicyValueNet<float>& grown) const {
  if (!optimizer) throw NnError("the weight file carries no optimizer state");
  Optimizer opt(optimizer->config, grown);
  const auto k = static_cast<std::size_t>(opt.moments_per_tensor());
  std::map<std::string, std::pair<std::size_t, const Tensor<float>*>> old;
  std::size_t slot = 0;
  for (const Tensor<float>& t : net->tensors())
    if (t.trainable()) {
      old[t.name] = {slot, &t};
      slot += k;
    }
  slot = 0;
  for (const Tensor<float>& t : grown.tensors()) {
    if (!t.trainable()) continue;
    if (const auto it = old.find(t.name); it != old.end())
      for (std::size_t m = 0; m < k; ++m)
        if (!embed_rows(optimizer->state[it->second.first + m], it->second.second->shape,
                        opt.state()[slot + m], t.shape))
          throw NnError("tensor '" + t.name + "' " + shape_text(t.shape) + " did not grow from " +
                        shape_text(it->second.second->shape));
    slot += k;
  }
  opt.set_steps(optimizer->steps);
  return opt;
}

void check_compatible(const LoadedNet& loaded, const std::string& source, int planes, int height,
                      int width, int actions, const std::string& tag) {
  const NetConfig& c = loaded.net->config();
  if (loaded.tag != tag)
    throw NnError(source + ": the net was trained for '" + loaded.tag + "', not for '" + tag + "'");
  if (c.input_planes != planes || c.height != height || c.width != width ||
      c.num_actions != actions) {
    std::ostringstream os;
    os << source << ": the net reads " << c.input_planes << "x" << c.height << "x" << c.width
       << " planes and answers " << c.num_actions << " actions; the game needs " << planes << "x"
       << height << "x" << width << " and " << actions;
    throw NnError(os.str());
  }
}

}  // namespace arbor::nn
