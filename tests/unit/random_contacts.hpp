#pragma once
// Contacts for the packed-record tests (packed_forces_test.cpp, packed_inputs_test.cpp): ascending by
// i with j > i, several a grain, as the pair list orders them.
#include <algorithm>
#include <cstdint>

#include "contact/contact_batch.hpp"
#include "core/rng.hpp"

namespace vibrochute::test {

// Contacts [0, m) of b (reserved): gi ascending up to last_i, gj within 9 slots after it.
inline void ascending_contacts(Rng& rng, ContactBatch& b, std::size_t m, std::uint32_t last_i) {
  std::uint32_t i = 0;
  for (std::size_t k = 0; k < m; ++k) {
    if (rng.uniform(0, 1) < 0.6)
      i = std::min<std::uint32_t>(i + 1 + static_cast<std::uint32_t>(rng.uniform(0, 2)), last_i);
    b.gi[k] = i, b.gj[k] = i + 1 + static_cast<std::uint32_t>(rng.uniform(0, 9));
  }
}

}  // namespace vibrochute::test
