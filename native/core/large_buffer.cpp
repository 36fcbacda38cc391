// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/large_buffer.h"

#include <cstdlib>

#ifdef __linux__
#include <sys/mman.h>
#endif

namespace pencilvox {

LargeBuffer::LargeBuffer(std::size_t bytes) : bytes_(bytes) {
  if (bytes == 0) return;
#ifdef __linux__
  void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) throw std::bad_alloc();
  if (bytes >= (std::size_t(4) << 20)) madvise(p, bytes, MADV_HUGEPAGE);  // a hint; failure is harmless
  data_ = p;
#else
  data_ = std::calloc(bytes, 1);
  if (!data_) throw std::bad_alloc();
#endif
}

void LargeBuffer::release() {
  if (!data_) return;
#ifdef __linux__
  munmap(data_, bytes_);
#else
  std::free(data_);
#endif
  data_ = nullptr;
}

}  // namespace pencilvox
