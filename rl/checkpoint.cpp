#include "rl/checkpoint.h"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/sha256.h"

namespace arbor::rl {
namespace {

constexpr char kMagic[8] = {'A', 'R', 'B', 'O', 'R', 'R', 'L', '\0'};
constexpr std::uint32_t kVersion = 1;
constexpr const char* kKindNames[] = {"float32", "float64", "uint64"};

template <class T>
void append(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}

class Reader {
 public:
  Reader(const std::string& bytes, std::size_t end, const std::string& source)
      : bytes_(bytes), end_(end), source_(source) {}
  template <class T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::string text(std::size_t n) {
    need(n);
    std::string s = bytes_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  void need(std::size_t n) const {
    if (n > end_ - pos_) throw CheckpointError(source_ + ": truncated checkpoint");
  }
  std::size_t pos() const { return pos_; }

 private:
  const std::string& bytes_;
  std::size_t end_, pos_ = 0;
  const std::string& source_;
};

}  // namespace

void Checkpoint::put(const std::string& name, std::span<const float> v) {
  Entry e;
  e.kind = 0;
  e.f32.assign(v.begin(), v.end());
  entries_[name] = std::move(e);
}
void Checkpoint::put(const std::string& name, std::span<const double> v) {
  Entry e;
  e.kind = 1;
  e.f64.assign(v.begin(), v.end());
  entries_[name] = std::move(e);
}
void Checkpoint::put(const std::string& name, std::span<const std::uint64_t> v) {
  Entry e;
  e.kind = 2;
  e.bits.assign(v.begin(), v.end());
  entries_[name] = std::move(e);
}

const Checkpoint::Entry& Checkpoint::find(const std::string& name, std::uint8_t kind,
                                          std::size_t expected) const {
  const auto it = entries_.find(name);
  if (it == entries_.end()) throw CheckpointError(source_ + ": no entry '" + name + "'");
  const Entry& e = it->second;
  if (e.kind != kind)
    throw CheckpointError(source_ + ": entry '" + name + "' holds " + kKindNames[e.kind] +
                          ", not " + kKindNames[kind]);
  const std::size_t n = kind == 0 ? e.f32.size() : kind == 1 ? e.f64.size() : e.bits.size();
  if (expected != kAny && n != expected)
    throw CheckpointError(source_ + ": entry '" + name + "' has " + std::to_string(n) +
                          " values, expected " + std::to_string(expected));
  return e;
}

std::vector<float> Checkpoint::floats(const std::string& name, std::size_t expected) const {
  return find(name, 0, expected).f32;
}
std::vector<double> Checkpoint::doubles(const std::string& name, std::size_t expected) const {
  return find(name, 1, expected).f64;
}
std::vector<std::uint64_t> Checkpoint::words(const std::string& name, std::size_t expected) const {
  return find(name, 2, expected).bits;
}

std::string Checkpoint::serialize() const {
  std::string out(kMagic, sizeof kMagic);
  append(out, kVersion);
  append(out, static_cast<std::uint32_t>(entries_.size()));
  for (const auto& [name, e] : entries_) {
    append(out, static_cast<std::uint32_t>(name.size()));
    out += name;
    append(out, e.kind);
    if (e.kind == 0) {
      append(out, static_cast<std::uint64_t>(e.f32.size()));
      for (float v : e.f32) append(out, v);
    } else if (e.kind == 1) {
      append(out, static_cast<std::uint64_t>(e.f64.size()));
      for (double v : e.f64) append(out, v);
    } else {
      append(out, static_cast<std::uint64_t>(e.bits.size()));
      for (std::uint64_t v : e.bits) append(out, v);
    }
  }
  out += sha256_hex(out);
  return out;
}

Checkpoint Checkpoint::parse(const std::string& bytes, const std::string& source) {
  if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    throw CheckpointError(source + ": not an Arbor RL checkpoint");
  if (bytes.size() < sizeof kMagic + 8 + 64)
    throw CheckpointError(source + ": truncated checkpoint");
  const std::size_t body = bytes.size() - 64;
  if (sha256_hex(std::string_view(bytes).substr(0, body)) != bytes.substr(body))
    throw CheckpointError(source + ": checksum mismatch (the file is damaged or truncated)");
  Reader r(bytes, body, source);
  r.text(sizeof kMagic);
  if (const auto version = r.get<std::uint32_t>(); version != kVersion)
    throw CheckpointError(source + ": checkpoint version " + std::to_string(version) +
                          " (this build reads " + std::to_string(kVersion) + ")");
  Checkpoint c;
  c.source_ = source;
  const auto count = r.get<std::uint32_t>();
  for (std::uint32_t i = 0; i < count; ++i) {
    const std::string name = r.text(r.get<std::uint32_t>());
    Entry e;
    e.kind = r.get<std::uint8_t>();
    if (e.kind > 2) throw CheckpointError(source + ": entry '" + name + "' has an unknown kind");
    const auto n = r.get<std::uint64_t>();
    r.need(n > (1ULL << 40) ? ~std::size_t{0} : n * (e.kind == 0 ? 4 : 8));
    for (std::uint64_t k = 0; k < n; ++k) {
      if (e.kind == 0) e.f32.push_back(r.get<float>());
      if (e.kind == 1) e.f64.push_back(r.get<double>());
      if (e.kind == 2) e.bits.push_back(r.get<std::uint64_t>());
    }
    c.entries_[name] = std::move(e);
  }
  if (r.pos() != body) throw CheckpointError(source + ": trailing bytes after the entries");
  return c;
}

void Checkpoint::save(const std::string& path) const {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    const std::string bytes = serialize();
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) throw CheckpointError(path + ": cannot write the checkpoint");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw CheckpointError(path + ": cannot write the checkpoint (" + ec.message() + ")");
}

Checkpoint Checkpoint::load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CheckpointError(path + ": cannot open the checkpoint");
  std::ostringstream s;
  s << in.rdbuf();
  return parse(s.str(), path);
}

void save(Checkpoint& c, const std::string& name, const Rng& rng) {
  const auto s = rng.state();
  c.put(name, std::span<const std::uint64_t>(s));
}

void restore(const Checkpoint& c, const std::string& name, Rng& rng) {
  const auto s = c.words(name, 4);
  rng.set_state({s[0], s[1], s[2], s[3]});
}

}  // namespace arbor::rl
