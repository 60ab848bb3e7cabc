#include <alight/port.hpp>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <vector>

namespace alight::detail {

// A free list that any thread may push to and only the owning output's stage
// pops from. With a single popper a node cannot be popped and pushed back
// between our read of head and our compare-exchange, so the classic ABA problem
// of lock-free stacks does not arise.
struct MessagePool::Impl {
  struct Node {
    Node* next;
  };
  size_t block_size;
  size_t block_align;
  std::atomic<Node*> head{nullptr};
  std::vector<void*> chunks;  // touched only by the popper (or at construction/destruction)
  size_t next_chunk = 4;
  std::atomic<size_t> blocks{0};

  void push(void* block) noexcept {
    auto* n = static_cast<Node*>(block);
    Node* h = head.load(std::memory_order_relaxed);
    do {
      n->next = h;
    } while (!head.compare_exchange_weak(h, n, std::memory_order_release, std::memory_order_relaxed));
  }

  void grow(size_t count) {
    auto* chunk = static_cast<char*>(::operator new(count * block_size, std::align_val_t(block_align)));
    chunks.push_back(chunk);
    for (size_t i = 0; i < count; ++i) push(chunk + i * block_size);
    blocks.fetch_add(count, std::memory_order_relaxed);
  }
};

MessagePool::MessagePool(size_t block_size, size_t block_align) : impl_(new Impl) {
  impl_->block_align = std::max({block_align, alignof(std::max_align_t), alignof(Impl::Node)});
  size_t a = impl_->block_align;
  impl_->block_size = (std::max(block_size, sizeof(Impl::Node)) + a - 1) / a * a;
  impl_->chunks.reserve(32);
}

MessagePool::~MessagePool() {
  for (void* c : impl_->chunks) ::operator delete(c, std::align_val_t(impl_->block_align));
  delete impl_;
}

void* MessagePool::acquire() {
  Impl::Node* h = impl_->head.load(std::memory_order_acquire);
  while (h) {
    Impl::Node* next = h->next;
    if (impl_->head.compare_exchange_weak(h, next, std::memory_order_acquire, std::memory_order_acquire))
      return h;
  }
  size_t n = impl_->next_chunk;
  impl_->next_chunk = std::min<size_t>(n * 2, 256);
  impl_->grow(n);
  return acquire();
}

void MessagePool::give_back(void* block) noexcept { impl_->push(block); }

void MessagePool::reserve(size_t n) {
  size_t have = impl_->blocks.load(std::memory_order_relaxed);
  if (n > have) impl_->grow(n - have);
}

size_t MessagePool::blocks() const { return impl_->blocks.load(std::memory_order_relaxed); }

}  // namespace alight::detail
