// Connections and message pools, directly: queue policies, ownership, and a
// two-thread stress test of the lock-free hand-over.

#include "engine.hpp"

#include <gtest/gtest.h>

#include <thread>

namespace {

using namespace alight::detail;

std::atomic<int64_t> g_live{0};

struct Msg {
  static constexpr std::string_view kType = "test.Msg";
  alight::Header header;
  uint64_t payload = 0;
  Msg() { ++g_live; }
  Msg(Msg&& o) noexcept : header(o.header), payload(o.payload) { ++g_live; }
  Msg& operator=(Msg&&) = default;
  ~Msg() { --g_live; }
};

struct Fixture {
  Engine engine;
  StageRuntime writer{&engine, 0, "w"};
  StageRuntime reader{&engine, 1, "r"};
  OutputPortImpl* out = writer.spec.add_output_impl("out", type_info_of<Msg>());
  InputPortImpl* in = reader.spec.add_input_impl("in", type_info_of<Msg>());
  uint64_t seq = 0;

  EnvelopeBase* make() {
    auto* e = new (out->pool.acquire()) Envelope<Msg>(Msg{});
    e->header = &e->value.header;
    e->destroy = &destroy_envelope<Msg>;
    e->pool = &out->pool;
    e->value.header.seq = ++seq;
    return e;
  }
};

uint64_t seq_of(EnvelopeBase* e) { return e->header->seq; }

TEST(Connection, LatestKeepsTheNewestAndCountsSuperseded) {
  Fixture f;
  {
    Connection c(f.out, f.in, QueuePolicy::kLatest, 1, false, {});
    uint64_t dropped = 0;
    EXPECT_EQ(c.push(f.make(), dropped), Connection::PushResult::kOk);
    EXPECT_EQ(c.push(f.make(), dropped), Connection::PushResult::kSuperseded);
    EXPECT_EQ(c.push(f.make(), dropped), Connection::PushResult::kSuperseded);
    EXPECT_EQ(c.pending(), 1u);
    EnvelopeBase* e = c.take();
    ASSERT_TRUE(e);
    EXPECT_EQ(seq_of(e), 3u);
    e->release();
    EXPECT_EQ(c.take(), nullptr);
    EXPECT_EQ(c.pending(), 0u);
  }
  EXPECT_EQ(g_live.load(), 0);
}

TEST(Connection, DropOldestKeepsTheLastN) {
  Fixture f;
  {
    Connection c(f.out, f.in, QueuePolicy::kDropOldest, 4, false, {});
    std::vector<uint64_t> dropped_seqs;
    for (int i = 0; i < 10; ++i) {
      uint64_t d = 0;
      if (c.push(f.make(), d) == Connection::PushResult::kDropped) dropped_seqs.push_back(d);
    }
    EXPECT_EQ(dropped_seqs, (std::vector<uint64_t>{1, 2, 3, 4, 5, 6}));
    EXPECT_EQ(c.pending(), 4u);
    for (uint64_t want = 7; want <= 10; ++want) {
      EnvelopeBase* e = c.take();
      ASSERT_TRUE(e);
      EXPECT_EQ(seq_of(e), want);
      e->release();
    }
    EXPECT_EQ(c.take(), nullptr);
  }
  EXPECT_EQ(g_live.load(), 0);
}

TEST(Connection, DropNewestKeepsTheFirstN) {
  Fixture f;
  {
    Connection c(f.out, f.in, QueuePolicy::kDropNewest, 4, false, {});
    std::vector<uint64_t> dropped_seqs;
    for (int i = 0; i < 6; ++i) {
      uint64_t d = 0;
      if (c.push(f.make(), d) == Connection::PushResult::kDropped) dropped_seqs.push_back(d);
    }
    EXPECT_EQ(dropped_seqs, (std::vector<uint64_t>{5, 6}));
    for (uint64_t want = 1; want <= 4; ++want) {
      EnvelopeBase* e = c.take();
      ASSERT_TRUE(e);
      EXPECT_EQ(seq_of(e), want);
      e->release();
    }
  }
  EXPECT_EQ(g_live.load(), 0);
}

TEST(Connection, TwoThreadsKeepOrderAndAccountForEveryMessage) {
  for (QueuePolicy policy : {QueuePolicy::kDropOldest, QueuePolicy::kDropNewest, QueuePolicy::kLatest}) {
    Fixture f;
    {
      Connection c(f.out, f.in, policy, 8, false, {});
      constexpr uint64_t kCount = 300000;
      std::atomic<bool> done{false};
      uint64_t dropped = 0, superseded = 0;
      std::thread writer([&] {
        for (uint64_t i = 0; i < kCount; ++i) {
          uint64_t d = 0;
          auto r = c.push(f.make(), d);
          dropped += r == Connection::PushResult::kDropped;
          superseded += r == Connection::PushResult::kSuperseded;
        }
        done.store(true);
      });
      uint64_t received = 0, last = 0, disorder = 0;
      for (;;) {
        bool finished = done.load();
        while (EnvelopeBase* e = c.take()) {
          disorder += seq_of(e) <= last;
          last = seq_of(e);
          ++received;
          e->release();
        }
        if (finished) break;
      }
      writer.join();
      EXPECT_EQ(disorder, 0u);
      EXPECT_EQ(received + dropped + superseded + c.stale.load(), kCount) << queue_policy_name(policy);
      EXPECT_GT(received, 0u);
    }
    EXPECT_EQ(g_live.load(), 0) << "every message was destroyed";
  }
}

TEST(MessagePool, RecyclesBlocksAcrossThreads) {
  MessagePool pool(64, 8);
  pool.reserve(8);
  EXPECT_EQ(pool.blocks(), 8u);
  std::vector<void*> blocks;
  for (int i = 0; i < 8; ++i) blocks.push_back(pool.acquire());
  std::thread other([&] {
    for (void* b : blocks) pool.give_back(b);
  });
  other.join();
  for (int i = 0; i < 8; ++i) pool.acquire();
  EXPECT_EQ(pool.blocks(), 8u) << "no new blocks while returned ones are free";
}

}  // namespace
