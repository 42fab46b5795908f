// File: byte_stream.h
//
// The little-endian byte streams of the raw Gaussian formats (docs/gaussian-buffers.md): Put
// appends a value's bytes; ByteReader reads them back with every read bounds-checked, so a
// decoder answers a short or corrupt buffer with an error instead of reading past it. x86-64 is
// little-endian, so a value's bytes in memory are its wire bytes.
#pragma once

#include <cstring>
#include <string>
#include <string_view>

namespace gaia {

template <typename T>
void Put(std::string& out, T v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

class ByteReader {
 public:
  explicit ByteReader(std::string_view bytes) : bytes_(bytes) {}

  template <typename T>
  bool Get(T& v) {
    if (bytes_.size() - pos_ < sizeof(T)) return false;
    std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return true;
  }
  bool GetFloats(float* v, size_t n) {
    if (n == 0) return true;  // v may be null then (an empty vector's data())
    if (n > (bytes_.size() - pos_) / sizeof(float)) return false;
    std::memcpy(v, bytes_.data() + pos_, n * sizeof(float));
    pos_ += n * sizeof(float);
    return true;
  }
  // Consumes the 8-byte magic `m`, or nothing when the bytes differ.
  bool Magic(const char (&m)[8]) {
    if (bytes_.size() - pos_ < 8 || std::memcmp(bytes_.data() + pos_, m, 8) != 0) return false;
    pos_ += 8;
    return true;
  }
  size_t remaining() const { return bytes_.size() - pos_; }
  std::string_view Rest() const { return bytes_.substr(pos_); }
  bool AtEnd() const { return pos_ == bytes_.size(); }

 private:
  std::string_view bytes_;
  size_t pos_ = 0;
};

}  // namespace gaia
