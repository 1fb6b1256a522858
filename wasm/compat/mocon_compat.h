// Force-included into every MuJoCo source file (never edited in place).
//
// MuJoCo 2.2.2 sorts with glibc's qsort_r, which emscripten 3.1.6's musl does
// not have. Native and wasm both use mocon_qsort_r instead, so that the two
// builds order equal keys identically (glibc's qsort_r is a merge sort, ours a
// heap sort: mixing them would make contact order differ between builds).
#ifndef MOCON_COMPAT_H_
#define MOCON_COMPAT_H_

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

void mocon_qsort_r(void* base, size_t n, size_t size,
                   int (*compar)(const void*, const void*, void*), void* arg);

#ifdef __cplusplus
}
#endif

#define qsort_r mocon_qsort_r

#endif  // MOCON_COMPAT_H_
