// SPDX-License-Identifier: GPL-3.0-or-later
/// @file large_buffer.h
/// @brief A zero-filled array for the canvas' big grids.
///
/// Anonymous memory from the kernel is zero already, so a paper of 150 MB
/// costs no fill pass, and on Linux the buffer asks for transparent huge
/// pages: first touches then fault 2 MB at a time instead of 4 KB, which
/// matters on virtual machines where each fault is expensive.
#pragma once

#include <cstddef>
#include <new>
#include <utility>

namespace pencilvox {

class LargeBuffer {
 public:
  LargeBuffer() = default;
  explicit LargeBuffer(std::size_t bytes);
  LargeBuffer(LargeBuffer&& o) noexcept : data_(std::exchange(o.data_, nullptr)), bytes_(std::exchange(o.bytes_, 0)) {}
  LargeBuffer& operator=(LargeBuffer&& o) noexcept {
    if (this != &o) {
      release();
      data_ = std::exchange(o.data_, nullptr);
      bytes_ = std::exchange(o.bytes_, 0);
    }
    return *this;
  }
  LargeBuffer(const LargeBuffer&) = delete;
  LargeBuffer& operator=(const LargeBuffer&) = delete;
  ~LargeBuffer() { release(); }

  void* data() const { return data_; }
  std::size_t bytes() const { return bytes_; }

 private:
  void release();
  void* data_ = nullptr;
  std::size_t bytes_ = 0;
};

/// A typed view of a LargeBuffer.
template <class T>
class LargeArray {
 public:
  LargeArray() = default;
  explicit LargeArray(std::size_t n) : buffer_(n * sizeof(T)), size_(n) {}
  T* data() { return static_cast<T*>(buffer_.data()); }
  const T* data() const { return static_cast<const T*>(buffer_.data()); }
  std::size_t size() const { return size_; }
  T& operator[](std::size_t i) { return data()[i]; }
  const T& operator[](std::size_t i) const { return data()[i]; }

 private:
  LargeBuffer buffer_;
  std::size_t size_ = 0;
};

}  // namespace pencilvox
