#pragma once
// VIBROCHUTE_SCALAR marks a function whose loops read grains through pair indices: the compiler
// would vectorise them with gathers (or emulated gathers), measured slower than its scalar code on
// AMD Zen 4 (make bench: the near pass 8.8 -> 6.6 us). Bits are the same either way.
#if defined(__GNUC__) && !defined(__clang__)
#define VIBROCHUTE_SCALAR [[gnu::optimize("no-tree-vectorize")]]
#else
#define VIBROCHUTE_SCALAR
#endif
