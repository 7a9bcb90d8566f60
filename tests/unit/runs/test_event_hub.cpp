// The event hub: fan-out, bounded queues that drop a slow subscriber, replay.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "server/events/event_hub.hpp"

using rotary::events::Event;
using rotary::events::EventHub;

TEST(EventHub, EverySubscriberGetsEveryEventInOrder) {
  EventHub hub;
  auto a = hub.subscribe(100);
  auto b = hub.subscribe(100);
  for (int i = 0; i < 10; ++i) hub.publish("point", "{\"i\":" + std::to_string(i) + "}");
  for (auto* s : {&a, &b}) {
    std::vector<Event> got;
    EXPECT_TRUE((*s)->take(got));
    ASSERT_EQ(got.size(), 10u);
    for (std::size_t i = 0; i < got.size(); ++i) {
      EXPECT_EQ(got[i].id, i + 1);
      EXPECT_EQ(got[i].data, "{\"i\":" + std::to_string(i) + "}");
    }
  }
  EXPECT_EQ(hub.published(), 10u);
}

TEST(EventHub, ASubscriberThatFallsBehindIsDroppedAndTheOthersCarryOn) {
  EventHub hub;
  auto slow = hub.subscribe(5);
  auto fast = hub.subscribe(1000);
  for (int i = 0; i < 20; ++i) {
    hub.publish("run", "{}");
    std::vector<Event> drain;
    fast->take(drain);
  }
  std::vector<Event> got;
  EXPECT_FALSE(slow->take(got)) << "the slow subscription must have ended";
  EXPECT_TRUE(slow->dropped());
  EXPECT_EQ(got.size(), 5u) << "it keeps what was queued before the limit";
  EXPECT_EQ(hub.dropped(), 1u);
  EXPECT_EQ(hub.subscribers(), 1u);
  std::vector<Event> more;
  hub.publish("run", "{}");
  EXPECT_TRUE(fast->take(more));
  EXPECT_EQ(more.size(), 1u);
}

TEST(EventHub, AReconnectingClientGetsWhatItMissed) {
  EventHub hub(8);
  for (int i = 0; i < 12; ++i) hub.publish("point", std::to_string(i));
  auto s = hub.subscribe(100, 9);  // saw up to id 9
  std::vector<Event> got;
  s->take(got);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got.front().id, 10u);
  EXPECT_EQ(got.back().id, 12u);
  auto fresh = hub.subscribe(100);
  got.clear();
  fresh->take(got);
  EXPECT_TRUE(got.empty()) << "without Last-Event-ID only new events";
}

TEST(EventHub, TheWakerFiresFromThePublisherAndOnClose) {
  EventHub hub;
  auto s = hub.subscribe(100);
  std::atomic<int> wakes{0};
  s->on_ready([&] { ++wakes; });
  EXPECT_EQ(wakes.load(), 0) << "nothing queued yet";
  std::thread publisher([&] { hub.publish("run", "{}"); });
  publisher.join();
  EXPECT_EQ(wakes.load(), 1);
  hub.close_all();
  EXPECT_EQ(wakes.load(), 2);
  std::vector<Event> got;
  EXPECT_FALSE(s->take(got));
  EXPECT_EQ(got.size(), 1u);
  EXPECT_FALSE(s->dropped());
}

TEST(EventHub, ConcurrentPublishersLoseNothingAndKeepIdsUnique) {
  EventHub hub;
  auto s = hub.subscribe(100'000);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&] {
      for (int i = 0; i < 1000; ++i) hub.publish("point", "{}");
    });
  }
  for (auto& t : threads) t.join();
  std::vector<Event> got;
  s->take(got);
  ASSERT_EQ(got.size(), 4000u);
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i].id, i + 1) << "ids are increasing in queue order";
}

TEST(EventHub, ADetailedFormGoesOnlyToSubscribersThatAskedAndIsNotReplayed) {
  EventHub hub;
  rotary::events::SubscriptionOptions wants;
  wants.detail = {"prediction"};
  EXPECT_FALSE(hub.wants_detail("prediction")) << "nobody subscribed yet";
  auto detailed = hub.subscribe(wants);
  auto compact = hub.subscribe(100);
  EXPECT_TRUE(hub.wants_detail("prediction"));
  EXPECT_FALSE(hub.wants_detail("point"));
  const auto curves = std::make_shared<const std::string>(R"({"modes":[],"curves":{}})");
  hub.publish("prediction", R"({"modes":[]})", curves);
  hub.publish("point", R"({"i":1})", std::make_shared<const std::string>(R"({"i":1,"more":true})"));
  std::vector<Event> got;
  detailed->take(got);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].text(), *curves);
  EXPECT_EQ(got[0].detail.get(), curves.get()) << "shared, not copied";
  EXPECT_EQ(got[1].text(), R"({"i":1})") << "detail of a type it did not ask for";
  got.clear();
  compact->take(got);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].text(), R"({"modes":[]})");
  EXPECT_EQ(got[0].detail, nullptr);
  // A reconnecting client gets the compact form of what it missed.
  auto replayed = hub.subscribe(wants, 0);
  got.clear();
  replayed->take(got);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].text(), R"({"modes":[]})");
  detailed.reset();
  replayed.reset();
  EXPECT_FALSE(hub.wants_detail("prediction")) << "once its subscribers are gone";
}

TEST(EventHub, ASubscriberIsDroppedWhenItsQueuedBytesPassTheLimit) {
  EventHub hub;
  rotary::events::SubscriptionOptions opts;
  opts.max_queue = 1000;
  opts.max_queue_bytes = 250'000;
  opts.detail = {"prediction"};
  auto s = hub.subscribe(opts);
  const auto big = std::make_shared<const std::string>(100'000, 'x');
  for (int i = 0; i < 3; ++i) hub.publish("prediction", "{}", big);
  std::vector<Event> got;
  EXPECT_FALSE(s->take(got)) << "the third 100 kB event is past 250 kB";
  EXPECT_TRUE(s->dropped());
  EXPECT_EQ(got.size(), 2u);
  // Taking empties the queue: a subscriber that keeps up is never dropped.
  auto kept = hub.subscribe(opts);
  for (int i = 0; i < 10; ++i) {
    hub.publish("prediction", "{}", big);
    got.clear();
    EXPECT_TRUE(kept->take(got));
  }
  EXPECT_FALSE(kept->dropped());
}

TEST(EventHub, ABehindSubscriberKeepsOnlyTheNewestDetailOfEachKey) {
  EventHub hub;
  rotary::events::SubscriptionOptions opts;
  opts.detail = {"prediction"};
  auto s = hub.subscribe(opts);
  auto compact = hub.subscribe(100);
  const auto detail = [](int i) { return std::make_shared<const std::string>(1000, static_cast<char>('a' + i)); };
  // Dataset 3's prediction three times and dataset 4's once, none taken meanwhile.
  hub.publish("prediction", R"({"n":0})", detail(0), "prediction 3 1");
  hub.publish("prediction", R"({"n":1})", detail(1), "prediction 4 1");
  hub.publish("prediction", R"({"n":2})", detail(2), "prediction 3 1");
  hub.publish("prediction", R"({"n":3})", detail(3), "prediction 3 1");
  std::vector<Event> got;
  EXPECT_TRUE(s->take(got));
  ASSERT_EQ(got.size(), 2u) << "dataset 3's older two are superseded";
  EXPECT_EQ(got[0].text(), *detail(1)) << "another key keeps its own, in order";
  EXPECT_EQ(got[1].text(), *detail(3)) << "the newest";
  EXPECT_EQ(got[1].id, 4u);
  // A compact subscriber gets every event: it asked for no detail to conflate.
  got.clear();
  compact->take(got);
  EXPECT_EQ(got.size(), 4u);
  // With the queue taken, the next detail of the same key has nothing to replace.
  hub.publish("prediction", R"({"n":4})", detail(4), "prediction 3 1");
  got.clear();
  s->take(got);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].text(), *detail(4));
}

TEST(EventHub, TheByteCapCountsBacklogAndIsBookedRightWhenADetailIsSuperseded) {
  EventHub hub;
  rotary::events::SubscriptionOptions opts;
  opts.max_queue_bytes = 2500;
  opts.detail = {"prediction"};
  auto s = hub.subscribe(opts);
  // One event over the cap on its own, to an empty queue: sent, not a drop.
  hub.publish("prediction", "{}", std::make_shared<const std::string>(4000, 'x'), "k");
  std::vector<Event> got;
  EXPECT_TRUE(s->take(got));
  EXPECT_EQ(got.size(), 1u);
  EXPECT_FALSE(s->dropped());
  // 1000-byte details of one key, never taken: each replaces the last, so the
  // queued bytes stay ~1000 and 100 of them never reach the 2500 cap.
  const auto kb = std::make_shared<const std::string>(1000, 'y');
  for (int i = 0; i < 100; ++i) hub.publish("prediction", "{}", kb, "k");
  EXPECT_FALSE(s->dropped()) << "superseded details must be unbooked";
  // Details of distinct keys do add up: the third passes 2500 bytes.
  auto t = hub.subscribe(opts);
  for (int i = 0; i < 3; ++i) hub.publish("prediction", "{}", kb, "k" + std::to_string(i));
  got.clear();
  EXPECT_FALSE(t->take(got));
  EXPECT_TRUE(t->dropped());
  EXPECT_EQ(got.size(), 2u);
}
