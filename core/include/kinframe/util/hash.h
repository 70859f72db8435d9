#pragma once
// The one hash of KinFrame: the prepared-trial cache's signatures and checksums, and the
// signature of every file whose content keys a cache (the joint limits, a learned model).

#include <cstdint>
#include <string>
#include <string_view>

namespace kinframe::util {

/// A 64-bit hash of what is fed to it: eight bytes at a time (multiply and fold), FNV-1a for the
/// tail, each piece length-delimited.
class Signature {
  public:
    Signature& add(std::string_view bytes);
    Signature& add(double v);
    Signature& add(int64_t v);
    [[nodiscard]] uint64_t getValue() const { return m_h; }
    /// 16 hexadecimal digits.
    [[nodiscard]] std::string getHex() const;

  private:
    uint64_t m_h = 1469598103934665603ull;
};

/// The signature of a file's bytes (16 hexadecimal digits).
[[nodiscard]] std::string hashBytes(std::string_view bytes);

} // namespace kinframe::util
