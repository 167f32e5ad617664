// The shading kernel for avx2 CPUs (compiled with -mavx2; see kernel_impl.inc). Where the
// compiler cannot target avx2, the entry points forward to the portable kernel.
#include "render/kernel_abi.h"

#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__AVX2__)
#include <immintrin.h>

#define VIREO_KERNEL_ISA 1
#define VIREO_KERNEL_LANES 8

namespace vireo::render::detail::avx2 {
#include "kernel_impl.inc"
}  // namespace vireo::render::detail::avx2

#else

namespace vireo::render::detail::avx2 {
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
}  // namespace vireo::render::detail::avx2

#endif
