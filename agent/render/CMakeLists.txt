find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)
vireo_library(render
  SOURCES world.cpp ground_textures.cpp sky.cpp kernel.cpp kernel_portable.cpp kernel_avx2.cpp
          kernel_avx512.cpp
          sensor.cpp camera_effects.cpp targets.cpp omni_renderer.cpp pinhole_renderer.cpp
  DEPS vireo::camera vireo::geometry opencv_core opencv_imgproc)
# The shading kernel is compiled three times from one source (kernel_impl.inc): for the baseline
# ISA, AVX2 and AVX-512, picked at run time (render/kernel.h). No FMA contraction and no
# approximate instructions, so all give the same bytes.
target_compile_options(vireo_render PRIVATE -ffp-contract=off -Wno-psabi)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  set_source_files_properties(kernel_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2")
  set_source_files_properties(kernel_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mavx512f;-mavx512bw")
endif()
