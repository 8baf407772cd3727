#include "sim/random.hpp"

namespace tunnelsim::sim {

uint64_t streamSeed(uint64_t scenario_seed, std::string_view stream_name) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (char c : stream_name) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ull;
  uint64_t z = scenario_seed ^ h;
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

}  // namespace tunnelsim::sim
