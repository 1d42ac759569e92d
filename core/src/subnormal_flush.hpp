#pragma once
// While alive, the calling thread treats subnormal floats as zero, as inputs and as results
// (x86 MXCSR flush-to-zero and denormals-are-zero), and restores its mode on destruction.
// Subnormal arithmetic costs tens of cycles an operation on common CPUs; in a network it arises
// where decaying conductances pass below FLT_MIN on their way to zero. Elsewhere a no-op.
#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

namespace neuroshard::detail {

class FlushSubnormals {
 public:
  explicit FlushSubnormals(bool on) {
#if defined(__SSE2__)
    if (on) {
      saved_ = _mm_getcsr();
      _mm_setcsr(saved_ | kFlushToZero | kDenormalsAreZero);
      active_ = true;
    }
#else
    (void)on;
#endif
  }
  ~FlushSubnormals() {
#if defined(__SSE2__)
    if (active_) _mm_setcsr(saved_);
#endif
  }
  FlushSubnormals(const FlushSubnormals&) = delete;
  FlushSubnormals& operator=(const FlushSubnormals&) = delete;

 private:
  static constexpr unsigned kFlushToZero = 0x8000, kDenormalsAreZero = 0x0040;
  unsigned saved_ = 0;
  bool active_ = false;
};

}  // namespace neuroshard::detail
