#pragma once
// A file's content as a short string, "HEX16:SIZE" (FNV-1a 64 of the bytes and their
// count): enough to notice that a file the run read was edited since, not a defence
// against a forger (who could as well edit the checkpoint that records it).
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace meltdem {

inline std::string contentHash(std::string_view bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char ch : bytes) {
    h ^= ch;
    h *= 1099511628211ull;
  }
  char b[48];
  std::snprintf(b, sizeof b, "%016llx:%zu", static_cast<unsigned long long>(h), bytes.size());
  return b;
}

}  // namespace meltdem
