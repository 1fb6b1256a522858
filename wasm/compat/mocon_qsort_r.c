// qsort_r with glibc's argument order, allocation-free (it runs inside
// mj_step's broadphase): insertion sort for short runs, heap sort otherwise.
#include <stddef.h>

static void swap_bytes(unsigned char* a, unsigned char* b, size_t size) {
  while (size--) {
    unsigned char t = *a;
    *a++ = *b;
    *b++ = t;
  }
}

static void sift_down(unsigned char* base, size_t root, size_t n, size_t size,
                      int (*compar)(const void*, const void*, void*), void* arg) {
  for (;;) {
    size_t child = 2 * root + 1;
    if (child >= n) return;
    if (child + 1 < n && compar(base + child * size, base + (child + 1) * size, arg) < 0) {
      child++;
    }
    if (compar(base + root * size, base + child * size, arg) >= 0) return;
    swap_bytes(base + root * size, base + child * size, size);
    root = child;
  }
}

void mocon_qsort_r(void* base_, size_t n, size_t size,
                   int (*compar)(const void*, const void*, void*), void* arg) {
  unsigned char* base = (unsigned char*)base_;
  if (n < 2 || size == 0) return;

  if (n <= 16) {
    for (size_t i = 1; i < n; i++) {
      for (size_t j = i; j > 0 && compar(base + (j - 1) * size, base + j * size, arg) > 0; j--) {
        swap_bytes(base + (j - 1) * size, base + j * size, size);
      }
    }
    return;
  }

  for (size_t i = n / 2; i-- > 0;) sift_down(base, i, n, size, compar, arg);
  for (size_t end = n - 1; end > 0; end--) {
    swap_bytes(base, base + end * size, size);
    sift_down(base, 0, end, size, compar, arg);
  }
}
