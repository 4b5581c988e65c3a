#pragma once
// VIBROCHUTE_SCALAR marks a function whose loops read grains through pair indices: the compiler
// would vectorise them with gathers (or emulated gathers), measured slower than its scalar code on
// AMD Zen 4 (make bench: force evaluation 19.6 -> 17.2 us). Bits are the same either way;
// cmake -DVIBROCHUTE_SCALAR_INDEXED=OFF lets the compiler vectorise them (for cores with fast gathers).
// Built outside CMake (no definition): scalar, the measured default.
#ifndef VIBROCHUTE_SCALAR_INDEXED
#define VIBROCHUTE_SCALAR_INDEXED 1
#endif
#if defined(__GNUC__) && !defined(__clang__) && VIBROCHUTE_SCALAR_INDEXED
#define VIBROCHUTE_SCALAR [[gnu::optimize("no-tree-vectorize")]]
#else
#define VIBROCHUTE_SCALAR
#endif
