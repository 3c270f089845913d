#pragma once
/// \file
/// \brief A 64-bit FNV-1a digest for cache keys of immutable models (robot,
/// group, scene). Not cryptographic; stable across runs and platforms with
/// IEEE doubles.

#include <cstdint>
#include <cstring>
#include <string>

#include <Eigen/Core>

namespace canny::cspace {

class ContentHash {
public:
  void addBytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) {
      h_ ^= p[i];
      h_ *= 1099511628211ULL;
    }
  }
  void add(double v) {
    if (v == 0.0) v = 0.0; // -0 and +0 hash alike
    addBytes(&v, sizeof v);
  }
  void add(long long v) { addBytes(&v, sizeof v); }
  void add(const std::string& s) {
    add(static_cast<long long>(s.size()));
    addBytes(s.data(), s.size());
  }
  void add(const Eigen::Vector3d& v) { add(v.x()); add(v.y()); add(v.z()); }
  std::uint64_t value() const { return h_; }
  std::string hex() const {
    static const char* d = "0123456789abcdef";
    std::string s(16, '0');
    for (int i = 0; i < 16; ++i) s[15 - i] = d[(h_ >> (4 * i)) & 15];
    return s;
  }

private:
  std::uint64_t h_ = 1469598103934665603ULL;
};

} // namespace canny::cspace
