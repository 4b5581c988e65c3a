#include "contact/pair_forces.hpp"

namespace vibrochute::detail {

std::size_t select_contacts(const Grains& g, const PairList& pl, ContactWorkspace& ws) {
  const std::size_t n = pl.size();
  // Padded to whole 8-byte words so the compaction can read the flags a word at a time.
  const std::size_t words = (n + 7) / 8;
  if (ws.touch.size() < words * 8) ws.touch.resize(words * 8);
  if (ws.touching.size() < n) ws.touching.resize(n);
  {
    const double* __restrict x = g.x.data();
    const double* __restrict y = g.y.data();
    const double* __restrict z = g.z.data();
    const double* __restrict rad = g.radius.data();
    const std::uint32_t* __restrict pi = pl.i.data();
    const std::uint32_t* __restrict pj = pl.j.data();
    const double* __restrict sx = pl.sx.data();
    const double* __restrict sy = pl.sy.data();
    std::uint8_t* __restrict touch = ws.touch.data();
    for (std::size_t p = 0; p < n; ++p) {
      const std::uint32_t i = pi[p], j = pj[p];
      const double dx = x[i] - x[j] + sx[p];
      const double dy = y[i] - y[j] + sy[p];
      const double dz = z[i] - z[j];
      const double rsq = dx * dx + dy * dy + dz * dz;
      const double radsum = rad[i] + rad[j];
      touch[p] = rsq < radsum * radsum ? 1 : 0;
    }
    for (std::size_t p = n; p < words * 8; ++p) touch[p] = 0;
  }
  // Compaction a word of eight flags at a time: most words hold no contact.
  std::size_t m = 0;
  const std::uint8_t* touch = ws.touch.data();
  std::uint32_t* __restrict touching = ws.touching.data();
  for (std::size_t w = 0; w < words; ++w) {
    std::uint64_t bits;
    std::memcpy(&bits, touch + 8 * w, 8);
    while (bits) {
      touching[m++] = static_cast<std::uint32_t>(8 * w + (std::countr_zero(bits) >> 3));
      bits &= bits - 1;
    }
  }
  return m;
}

}  // namespace vibrochute::detail
