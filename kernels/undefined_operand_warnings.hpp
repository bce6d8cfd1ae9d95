// GCC 12 warns about the deliberately undefined pass-through operand of its own AVX-512 intrinsics (sqrt, the
// rounding of exp and sincos), which xsimd calls: code that calls them sits between these two macros.
#pragma once

#if defined(__GNUC__) && !defined(__clang__)
/// Turns the warnings off (a diagnostic push).
#define VS_UNDEFINED_OPERAND_WARNINGS_OFF                                                                              \
  _Pragma("GCC diagnostic push") _Pragma("GCC diagnostic ignored \"-Wuninitialized\"")                                 \
      _Pragma("GCC diagnostic ignored \"-Wmaybe-uninitialized\"")
/// Turns them back on (the matching pop).
#define VS_UNDEFINED_OPERAND_WARNINGS_ON _Pragma("GCC diagnostic pop")
#else
#define VS_UNDEFINED_OPERAND_WARNINGS_OFF
#define VS_UNDEFINED_OPERAND_WARNINGS_ON
#endif
