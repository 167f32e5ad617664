// The shading kernel for AVX-512 CPUs (F, BW: compiled with -mavx512f -mavx512bw; see
// kernel_impl.inc). Where the compiler cannot target them, the entry points forward to the portable
// kernel.
#include "render/kernel_abi.h"

#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__AVX512F__) && defined(__AVX512BW__)
#include <immintrin.h>

#define VIREO_KERNEL_ISA 2
#define VIREO_KERNEL_LANES 16

// GCC 12 reports the AVX-512 intrinsics' own _mm512_undefined_* operands as maybe-uninitialized.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
namespace vireo::render::detail::avx512 {
#include "kernel_impl.inc"
}  // namespace vireo::render::detail::avx512
#pragma GCC diagnostic pop

#else

namespace vireo::render::detail::avx512 {
void shade_bgrx(const KernelInput& in, const RayArrays& rays, std::uint32_t* out) {
  portable::shade_bgrx(in, rays, out);
}
void shade_rgb(const KernelInput& in, const RayArrays& rays, float* r, float* g, float* b) {
  portable::shade_rgb(in, rays, r, g, b);
}
void add_noise(std::uint8_t* data, std::size_t n, std::uint64_t seed, double sigma) {
  portable::add_noise(data, n, seed, sigma);
}
void blur3(const std::uint8_t* src, std::uint8_t* dst, int width, int height, int k0, int k1,
           std::uint8_t* scratch) {
  portable::blur3(src, dst, width, height, k0, k1, scratch);
}
}  // namespace vireo::render::detail::avx512

#endif
