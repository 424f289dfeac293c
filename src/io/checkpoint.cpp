#include "src/io/checkpoint.hpp"
#include <fcntl.h>
#include <unistd.h>
#include <cerrno>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace mpcflow::io {
namespace {
constexpr char magic[8] = {'M', 'P', 'C', 'F', 'C', 'K', 'P', 'T'};
constexpr char end_magic[8] = {'M', 'P', 'C', 'F', 'E', 'N', 'D', '\0'};
constexpr size_t header_size = 16, trailer_size = 16;

uint64_t fnv1a(const char* p, size_t n) {
  uint64_t h = 14695981039346656037ull;  // FNV-1a 64 offset basis
  for (size_t i = 0; i < n; ++i) {
    h ^= uint8_t(p[i]);
    h *= 1099511628211ull;
  }
  return h;
}
template <class T> void append(std::string& s, T x) { s.append(reinterpret_cast<const char*>(&x), sizeof(T)); }
template <class T> T read_at(const std::string& s, size_t at) {
  T x;
  std::memcpy(&x, s.data() + at, sizeof(T));
  return x;
}
size_t dtype_size(DType t) {
  switch (t) {
    case DType::bytes: return 1;
    case DType::i32: case DType::u32: case DType::f32: return 4;
    case DType::i64: case DType::f64: return 8;
  }
  return 0;
}
}  // namespace

const char* dtype_name(DType t) {
  static const char* names[] = {"bytes", "int32", "int64", "uint32", "float32", "float64"};
  return uint8_t(t) <= 5 ? names[uint8_t(t)] : "unknown";
}

void CheckpointWriter::put_raw(const std::string& name, DType type, uint64_t count, const void* data, size_t n_bytes) {
  if (name.empty() || name.size() > 65535) throw std::invalid_argument("checkpoint: bad array name '" + name + "'");
  append(records_, uint16_t(name.size()));
  records_ += name;
  append(records_, uint8_t(type));
  append(records_, count);
  if (n_bytes) records_.append(static_cast<const char*>(data), n_bytes);
  ++n_records_;
}

std::string CheckpointWriter::bytes() const {
  std::string s(magic, sizeof magic);
  append(s, checkpoint_version);
  append(s, n_records_);
  s += records_;
  append(s, fnv1a(s.data(), s.size()));
  s.append(end_magic, sizeof end_magic);
  return s;
}

void CheckpointWriter::write(const std::string& path) const {
  const std::string data = bytes(), tmp = path + ".partial";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw std::runtime_error("cannot write checkpoint " + tmp + ": " + std::strerror(errno));
  size_t done = 0;
  while (done < data.size()) {
    const ssize_t k = ::write(fd, data.data() + done, data.size() - done);
    if (k <= 0) {
      const int err = errno;
      ::close(fd);
      throw std::runtime_error("writing checkpoint " + tmp + " failed: " + std::strerror(err));
    }
    done += size_t(k);
  }
  // on disk before the rename, so a power cut leaves the old or the new file, never a torn one
  if (::fsync(fd) != 0 || ::close(fd) != 0) throw std::runtime_error("cannot flush checkpoint " + tmp + ": " + std::strerror(errno));
  if (::access(path.c_str(), F_OK) == 0 && std::rename(path.c_str(), (path + ".prev").c_str()) != 0)
    throw std::runtime_error("cannot keep the previous checkpoint as " + path + ".prev: " + std::strerror(errno));
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot rename " + tmp + " to " + path + ": " + std::strerror(errno));
}

CheckpointReader CheckpointReader::open(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw CheckpointError(path + ": cannot open the checkpoint (" + std::strerror(errno) + ")");
  std::ostringstream s;
  s << f.rdbuf();
  return CheckpointReader(s.str(), path);
}

CheckpointReader::CheckpointReader(std::string bytes, std::string origin) : bytes_(std::move(bytes)), origin_(std::move(origin)) {
  const std::string& b = bytes_;
  if (b.size() < sizeof magic || std::memcmp(b.data(), magic, sizeof magic) != 0)
    throw CheckpointError(origin_ + ": not an mpcflow checkpoint (the file does not start with \"MPCFCKPT\")");
  if (b.size() < header_size + trailer_size || std::memcmp(b.data() + b.size() - 8, end_magic, 8) != 0)
    throw CheckpointError(origin_ + ": truncated checkpoint (" + std::to_string(b.size()) + " bytes, no end marker)");
  const uint32_t version = read_at<uint32_t>(b, 8);
  if (version != checkpoint_version)
    throw CheckpointError(origin_ + ": checkpoint format version " + std::to_string(version) + "; this mpcflow reads version " +
                          std::to_string(checkpoint_version));
  const size_t body = b.size() - trailer_size;
  if (read_at<uint64_t>(b, body) != fnv1a(b.data(), body))
    throw CheckpointError(origin_ + ": corrupted checkpoint (checksum mismatch)");
  const uint32_t n = read_at<uint32_t>(b, 12);
  size_t at = header_size;
  for (uint32_t i = 0; i < n; ++i) {
    // a valid checksum over malformed records: a foreign writer; check every bound anyway
    if (at + 2 > body) throw CheckpointError(origin_ + ": malformed checkpoint (record " + std::to_string(i) + " past the end)");
    const uint16_t len = read_at<uint16_t>(b, at);
    at += 2;
    if (at + len + 9 > body) throw CheckpointError(origin_ + ": malformed checkpoint (record " + std::to_string(i) + " past the end)");
    const std::string name = b.substr(at, len);
    at += len;
    const auto type = DType(read_at<uint8_t>(b, at));
    const uint64_t count = read_at<uint64_t>(b, at + 1);
    at += 9;
    const size_t sz = dtype_size(type);
    if (sz == 0 || count > (body - at) / sz)
      throw CheckpointError(origin_ + ": malformed checkpoint (array '" + name + "' has a bad type or size)");
    records_[name] = {type, count, at};
    at += count * sz;
  }
  if (at != body) throw CheckpointError(origin_ + ": malformed checkpoint (bytes after the last record)");
}

const CheckpointReader::Record& CheckpointReader::record(const std::string& name, const char* wanted) const {
  const auto it = records_.find(name);
  if (it == records_.end())
    throw CheckpointError(origin_ + ": the checkpoint has no array '" + name + "'" + (wanted ? std::string(" (") + wanted + ")" : "") +
                          ": written by another kind of scene or version");
  return it->second;
}

void CheckpointReader::check_type(const std::string& name, const Record& r, DType t) const {
  if (r.type != t)
    throw CheckpointError(origin_ + ": array '" + name + "' holds " + dtype_name(r.type) + ", expected " + dtype_name(t));
}
}  // namespace mpcflow::io
