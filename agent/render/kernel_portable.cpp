// The shading kernel for any CPU (the reference; see kernel_impl.inc).
#include "render/kernel_abi.h"

#include <cmath>
#include <cstdint>
#include <cstring>

#define VIREO_KERNEL_ISA 0
#define VIREO_KERNEL_LANES 8

namespace vireo::render::detail::portable {
#include "kernel_impl.inc"
}  // namespace vireo::render::detail::portable
