// The one cancellation type: a shared flag, a deadline, and either of two.
#include "core/util/cancel.h"

#include <gtest/gtest.h>

#include <thread>

using namespace lcnp;
using namespace std::chrono_literals;

TEST(CancelToken, TheDefaultNeverCancelsAndCopiesShareTheFlag) {
  const CancelToken never;
  never.cancel();  // no flag: nothing to set
  EXPECT_FALSE(never.cancelled());
  const CancelToken a = CancelToken::flag();
  const CancelToken b = a;
  EXPECT_FALSE(b.cancelled());
  a.cancel();
  EXPECT_TRUE(b.cancelled());
  EXPECT_THROW(b.throwIfCancelled(), Cancelled);
  b.reset();
  EXPECT_FALSE(a.cancelled());
  EXPECT_NO_THROW(a.throwIfCancelled());
  EXPECT_FALSE(CancelToken::flag().cancelled()) << "a new flag is its own";
}

TEST(CancelToken, ADeadlineCancelsOnceItHasPassed) {
  EXPECT_TRUE(CancelToken::deadline(CancelToken::Clock::now()).cancelled());
  EXPECT_FALSE(CancelToken::after(1h).cancelled());
  const CancelToken soon = CancelToken::after(20ms);
  EXPECT_FALSE(soon.cancelled());
  std::this_thread::sleep_for(30ms);
  EXPECT_TRUE(soon.cancelled());
  soon.reset();  // a deadline is not re-armed
  EXPECT_TRUE(soon.cancelled());
}

TEST(CancelToken, EitherOfTwoCancelsWhenOneDoesAndKeepsTheEarlierDeadline) {
  const CancelToken user = CancelToken::flag();
  const CancelToken either = user || CancelToken::after(1h);
  EXPECT_FALSE(either.cancelled());
  user.cancel();
  EXPECT_TRUE(either.cancelled());
  user.reset();
  EXPECT_TRUE((CancelToken::after(1h) || CancelToken::deadline(CancelToken::Clock::now())).cancelled());
  EXPECT_TRUE((CancelToken::deadline(CancelToken::Clock::now()) || CancelToken::after(1h)).cancelled());
  // cancel() on the combination sets the flags it watches, so the user's token sees it too
  either.cancel();
  EXPECT_TRUE(user.cancelled());
}

TEST(CancelToken, ACancelFromAnotherThreadIsSeen) {
  const CancelToken t = CancelToken::flag();
  std::thread other([t] { t.cancel(); });
  other.join();
  EXPECT_TRUE(t.cancelled());
}
