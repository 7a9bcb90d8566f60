// One socket's mailbox of a trainer session (issue 17, server/trainers/session_peer):
// state frames conflate (a slow client gets the newest, never a queue), answers wait
// in a short bounded queue ahead of the state, the end frame comes last and then the
// mailbox says it is done, the close is heard once, and the hooks and the waker are
// called.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "server/trainers/session_peer.hpp"

namespace rotary::session_peer_tests {

using trainers::PeerGone;
using trainers::SessionPeer;

std::shared_ptr<const std::string> frame(const std::string& s) { return std::make_shared<const std::string>(s); }

TEST(SessionPeer, StateFramesConflateToTheNewest) {
  SessionPeer peer({});
  peer.offer_state(frame("state 1"));
  peer.offer_state(frame("state 2"));
  peer.offer_state(frame("state 3"));
  std::vector<std::string> out;
  EXPECT_TRUE(peer.next(out)) << "not finished: the socket goes on";
  EXPECT_EQ(out, std::vector<std::string>{"state 3"}) << "only the newest state frame, never a queue";
  EXPECT_EQ(peer.conflated(), 2u) << "two frames were replaced before they were sent";

  out.clear();
  EXPECT_TRUE(peer.next(out));
  EXPECT_TRUE(out.empty()) << "a frame is sent once";

  // A frame taken before the next is offered is not conflated.
  peer.offer_state(frame("state 4"));
  EXPECT_TRUE(peer.next(out));
  EXPECT_EQ(out, std::vector<std::string>{"state 4"});
  EXPECT_EQ(peer.conflated(), 2u);
}

TEST(SessionPeer, RepliesComeBeforeTheStateAndAreBoundedAtMaxReplies) {
  SessionPeer peer({});
  const std::size_t sent = SessionPeer::max_replies + 5;
  for (std::size_t i = 0; i < sent; ++i) peer.reply("error " + std::to_string(i));
  peer.offer_state(frame("state"));
  std::vector<std::string> out;
  EXPECT_TRUE(peer.next(out));
  ASSERT_EQ(out.size(), SessionPeer::max_replies + 1) << "max_replies answers, the rest dropped, then the state";
  for (std::size_t i = 0; i < SessionPeer::max_replies; ++i) {
    EXPECT_EQ(out[i], "error " + std::to_string(i)) << "the first ones are kept, in order";
  }
  EXPECT_EQ(out.back(), "state");
  EXPECT_EQ(peer.conflated(), 0u) << "answers are not state frames";

  // Once taken, the queue has room again.
  out.clear();
  peer.reply("again");
  EXPECT_TRUE(peer.next(out));
  EXPECT_EQ(out, std::vector<std::string>{"again"});
}

TEST(SessionPeer, FinishGivesTheLastMessageLastThenFalse) {
  SessionPeer peer({});
  peer.reply("error");
  peer.offer_state(frame("state"));
  EXPECT_FALSE(peer.finished());
  peer.finish(R"({"type":"end"})");
  EXPECT_TRUE(peer.finished());
  // Nothing after the end: later offers, answers and ends are ignored.
  peer.offer_state(frame("late state"));
  peer.reply("late error");
  peer.finish("a second end");

  std::vector<std::string> out;
  EXPECT_FALSE(peer.next(out)) << "finished: the socket closes after these";
  EXPECT_EQ(out, (std::vector<std::string>{"error", "state", R"({"type":"end"})"}));
  out.clear();
  EXPECT_FALSE(peer.next(out));
  EXPECT_TRUE(out.empty()) << "the last message is given once";
}

TEST(SessionPeer, FinishWithNothingPendingGivesOnlyTheLastMessage) {
  SessionPeer peer({});
  peer.finish("end");
  std::vector<std::string> out;
  EXPECT_FALSE(peer.next(out));
  EXPECT_EQ(out, std::vector<std::string>{"end"});
}

TEST(SessionPeer, TheHooksAreCalledAndTheCloseOnlyOnce) {
  int opened = 0;
  std::vector<std::string> messages;
  std::vector<PeerGone> closes;
  SessionPeer* seen = nullptr;
  SessionPeer::Hooks hooks;
  hooks.open = [&] { ++opened; };
  hooks.message = [&](SessionPeer& p, std::string_view text) {
    seen = &p;
    messages.emplace_back(text);
    p.reply("answer to " + std::string(text));
  };
  hooks.close = [&](SessionPeer& p, PeerGone why) {
    EXPECT_EQ(&p, seen);
    closes.push_back(why);
  };
  SessionPeer peer(std::move(hooks));
  peer.on_open();
  EXPECT_EQ(opened, 1);
  peer.on_message(R"({"rudder": 1})");
  EXPECT_EQ(seen, &peer) << "the message hook is given the peer to answer on";
  EXPECT_EQ(messages, std::vector<std::string>{R"({"rudder": 1})"});
  std::vector<std::string> out;
  EXPECT_TRUE(peer.next(out));
  EXPECT_EQ(out, std::vector<std::string>{R"(answer to {"rudder": 1})"});

  peer.on_close(PeerGone::vanished);
  peer.on_close(PeerGone::closed);
  peer.on_close(PeerGone::server_stopping);
  EXPECT_EQ(closes, std::vector<PeerGone>{PeerGone::vanished}) << "once, with the first reason";
}

TEST(SessionPeer, WithoutHooksNothingHappens) {
  SessionPeer peer({});
  peer.on_open();
  peer.on_message("x");
  peer.on_close(PeerGone::closed);
  std::vector<std::string> out;
  EXPECT_TRUE(peer.next(out));
  EXPECT_TRUE(out.empty());
}

TEST(SessionPeer, EveryOfferAnswerAndEndWakesTheSocket) {
  SessionPeer peer({});
  peer.offer_state(frame("before the socket is ready"));  // no waker yet: nothing to call
  int wakes = 0;
  peer.on_ready([&] { ++wakes; });
  peer.offer_state(frame("a"));
  EXPECT_EQ(wakes, 1);
  peer.reply("b");
  EXPECT_EQ(wakes, 2);
  peer.finish("c");
  EXPECT_EQ(wakes, 3);
  // The waker may be replaced (the socket ends its wait: a no-op waker).
  int others = 0;
  peer.on_ready([&] { ++others; });
  peer.offer_state(frame("ignored after the end"));
  EXPECT_EQ(wakes, 3);
  EXPECT_EQ(others, 0) << "nothing is woken for an offer that is ignored";
}

}  // namespace rotary::session_peer_tests
