/// @file
/// Which implementation of the per-pixel shading the renderers use. All produce the same bytes
/// (the portable one is the reference); the widest the CPU supports is picked automatically.
/// Process-wide; safe to change between frames from any thread.
#pragma once

namespace vireo::render {

enum class Kernel {
  automatic,  ///< AVX-512, else AVX2, else portable, as the CPU supports
  portable,   ///< baseline x86-64 / any CPU
  avx2,       ///< 8 lanes; falls back to portable when the CPU lacks AVX2
  avx512,     ///< 16 lanes (AVX-512F); falls back to AVX2 or portable
};

void set_kernel(Kernel kernel);
/// The kernel actually used (never `automatic`).
Kernel active_kernel();

}  // namespace vireo::render
