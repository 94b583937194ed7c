// SPDX-License-Identifier: MIT
// amphibox — RGBA8 to yuv420p (BT.709, limited range) in plain C, for the
// clip recorder's encoder thread. Compiled with -O3 (CMakeLists.txt) so that
// GCC vectorises the row loops; on x86-64 it also makes an AVX2 copy of the
// function and picks one when the program loads (target_clones, an ifunc).
// On this project's 2-core machine a 1280x720 frame took 1.79 ms at -O2,
// 1.18 ms at -O3 and 0.66 ms with the AVX2 copy, the same bytes each time
// (tests/amph_bench_render prints it).
#include "video_mp4.h"

/* BT.709 from full-range RGB to limited-range YUV, times 65536:
   Y = 16 + 219/255 (0.2126 R + 0.7152 G + 0.0722 B),
   Cb = 128 + 224/255 (B - Y') / 1.8556, Cr = 128 + 224/255 (R - Y') / 1.5748. */
enum { KYR = 11966, KYG = 40254, KYB = 4064 };
enum { KUR = -6596, KUG = -22188, KUB = 28784 };
enum { KVR = 28784, KVG = -26145, KVB = -2639 };

/* ifunc resolvers run before the sanitizers' runtimes start: one plain copy there */
#if defined(__x86_64__) && defined(__GNUC__) && defined(__ELF__) && !defined(__SANITIZE_ADDRESS__) &&                \
    !defined(__SANITIZE_THREAD__)
#if defined(__has_feature)
#if !__has_feature(address_sanitizer) && !__has_feature(thread_sanitizer) && !__has_feature(memory_sanitizer)
#define AMPH_YUV_CLONES __attribute__((target_clones("avx2", "default")))
#endif
#else
#define AMPH_YUV_CLONES __attribute__((target_clones("avx2", "default")))
#endif
#endif
#ifndef AMPH_YUV_CLONES
#define AMPH_YUV_CLONES
#endif

AMPH_YUV_CLONES
void amph_rgba_to_yuv420(const uint8_t *rgba, size_t stride, int width, int height, uint8_t *const plane[3],
                         const int plane_stride[3]) {
    for (int y = 0; y < height; y += 2) {
        const uint8_t *r0 = rgba + (size_t)y * stride, *r1 = r0 + stride;
        uint8_t *y0 = plane[0] + (size_t)y * (size_t)plane_stride[0], *y1 = y0 + plane_stride[0];
        uint8_t *u = plane[1] + (size_t)(y / 2) * (size_t)plane_stride[1];
        uint8_t *v = plane[2] + (size_t)(y / 2) * (size_t)plane_stride[2];
        for (int x = 0; x < width; x++) {
            const uint8_t *a = r0 + 4 * x, *b = r1 + 4 * x;
            y0[x] = (uint8_t)((KYR * a[0] + KYG * a[1] + KYB * a[2] + (16 << 16) + 32768) >> 16);
            y1[x] = (uint8_t)((KYR * b[0] + KYG * b[1] + KYB * b[2] + (16 << 16) + 32768) >> 16);
        }
        for (int x = 0; x < width / 2; x++) {
            const uint8_t *a = r0 + 8 * x, *b = r1 + 8 * x;
            /* sums of the 2 x 2 block: the mean's coefficients take 2 more bits */
            const int R = a[0] + a[4] + b[0] + b[4], G = a[1] + a[5] + b[1] + b[5], B = a[2] + a[6] + b[2] + b[6];
            u[x] = (uint8_t)((KUR * R + KUG * G + KUB * B + (128 << 18) + (1 << 17)) >> 18);
            v[x] = (uint8_t)((KVR * R + KVG * G + KVB * B + (128 << 18) + (1 << 17)) >> 18);
        }
    }
}
