#pragma once
// Checkpoint files: named, typed arrays in one documented binary file (docs/checkpoint.md), no
// library needed to read it. Layout (little-endian):
//   "MPCFCKPT"  u32 version  u32 n_records
//   n_records x { u16 name_length, name, u8 type, u64 count, count values }
//   u64 FNV-1a-64 of every byte before it, "MPCFEND\0"
// A file that is not a checkpoint, truncated, corrupted (checksum) or of another version is
// rejected with a CheckpointError naming the file and what is wrong.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace mpcflow::io {
struct CheckpointError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline constexpr uint32_t checkpoint_version = 1;
enum class DType : uint8_t { bytes = 0, i32 = 1, i64 = 2, u32 = 3, f32 = 4, f64 = 5 };
const char* dtype_name(DType t);

template <class T> constexpr DType dtype_of() {
  if constexpr (std::is_same_v<T, char>) return DType::bytes;
  else if constexpr (std::is_same_v<T, int32_t>) return DType::i32;
  else if constexpr (std::is_same_v<T, int64_t>) return DType::i64;
  else if constexpr (std::is_same_v<T, uint32_t>) return DType::u32;
  else if constexpr (std::is_same_v<T, float>) return DType::f32;
  else {
    static_assert(std::is_same_v<T, double>, "checkpoint arrays hold char, int32, int64, uint32, float or double");
    return DType::f64;
  }
}

class CheckpointWriter {
 public:
  template <class T> void put(const std::string& name, const T* data, size_t n) {
    if constexpr (std::is_floating_point_v<T>)
      for (size_t i = 0; i < n && non_finite_.empty(); ++i)
        if (!std::isfinite(data[i])) non_finite_ = name;
    put_raw(name, dtype_of<T>(), n, data, n * sizeof(T));
  }
  template <class T> void put(const std::string& name, const std::vector<T>& v) { put(name, v.data(), v.size()); }
  template <class T> void put_scalar(const std::string& name, T x) { put(name, &x, 1); }
  void put_text(const std::string& name, const std::string& s) { put(name, s.data(), s.size()); }
  // The whole file's bytes (header, records, checksum).
  std::string bytes() const;
  // Writes path atomically: to path.partial, flushed to disk, then an existing path becomes
  // path.prev and path.partial becomes path. Throws std::runtime_error on an I/O failure.
  void write(const std::string& path) const;
  // The first floating-point array holding a NaN or inf ("" if none): a state not to save.
  const std::string& non_finite_array() const { return non_finite_; }

 private:
  void put_raw(const std::string& name, DType type, uint64_t count, const void* data, size_t n_bytes);
  std::string records_, non_finite_;
  uint32_t n_records_ = 0;
};

class CheckpointReader {
 public:
  // Reads and validates a file (or, for tests, bytes); `origin` names it in messages.
  static CheckpointReader open(const std::string& path);
  CheckpointReader(std::string bytes, std::string origin);

  bool has(const std::string& name) const { return records_.count(name) > 0; }
  size_t count(const std::string& name) const { return record(name, nullptr).count; }
  template <class T> std::vector<T> get(const std::string& name) const {
    const Record& r = record(name, dtype_name(dtype_of<T>()));
    check_type(name, r, dtype_of<T>());
    std::vector<T> out(r.count);
    if (r.count) std::memcpy(out.data(), bytes_.data() + r.offset, r.count * sizeof(T));
    return out;
  }
  // Exactly n values into data: a different count means the file is of another system.
  template <class T> void get_into(const std::string& name, T* data, size_t n) const {
    const Record& r = record(name, dtype_name(dtype_of<T>()));
    check_type(name, r, dtype_of<T>());
    if (r.count != n)
      throw CheckpointError(origin_ + ": array '" + name + "' has " + std::to_string(r.count) + " values; this system needs " +
                            std::to_string(n));
    if (n) std::memcpy(data, bytes_.data() + r.offset, n * sizeof(T));
  }
  template <class T> T scalar(const std::string& name) const {
    T x{};
    get_into(name, &x, 1);
    return x;
  }
  std::string text(const std::string& name) const {
    const auto v = get<char>(name);
    return std::string(v.begin(), v.end());
  }
  const std::string& origin() const { return origin_; }

 private:
  struct Record {
    DType type;
    uint64_t count;
    size_t offset;
  };
  const Record& record(const std::string& name, const char* wanted) const;
  void check_type(const std::string& name, const Record& r, DType t) const;
  std::string bytes_, origin_;
  std::map<std::string, Record> records_;
};
}  // namespace mpcflow::io
