// The login guard's backoff: doubling from 0.1 s up to 30 s per address, reset by a success.
#include "server/login_guard.h"

#include <gtest/gtest.h>

namespace huddle::server {
namespace {

using namespace std::chrono_literals;

TEST(LoginGuardTest, EachFailureDoublesTheWaitUpToThirtySeconds) {
  EXPECT_DOUBLE_EQ(LoginGuard::backoff_seconds(1), 0.1);
  EXPECT_DOUBLE_EQ(LoginGuard::backoff_seconds(2), 0.2);
  EXPECT_DOUBLE_EQ(LoginGuard::backoff_seconds(9), 25.6);
  EXPECT_DOUBLE_EQ(LoginGuard::backoff_seconds(10), 30);
  EXPECT_DOUBLE_EQ(LoginGuard::backoff_seconds(1000), 30);
}

TEST(LoginGuardTest, AnAddressWaitsAfterAFailureAndASuccessResetsIt) {
  LoginGuard guard;
  const auto t0 = LoginGuard::Clock::now();
  EXPECT_FALSE(guard.wait("10.0.0.1", t0));
  EXPECT_EQ(guard.failed("10.0.0.1", t0), 1);
  ASSERT_TRUE(guard.wait("10.0.0.1", t0 + 50ms));
  EXPECT_NEAR(*guard.wait("10.0.0.1", t0 + 50ms), 0.05, 1e-6);
  EXPECT_FALSE(guard.wait("10.0.0.2", t0 + 50ms)) << "another address is not held back";
  EXPECT_FALSE(guard.wait("10.0.0.1", t0 + 100ms));
  EXPECT_EQ(guard.failed("10.0.0.1", t0 + 100ms), 2);
  EXPECT_TRUE(guard.wait("10.0.0.1", t0 + 250ms)) << "0.2 s after the second failure";
  EXPECT_FALSE(guard.wait("10.0.0.1", t0 + 300ms));
  guard.succeeded("10.0.0.1");
  EXPECT_EQ(guard.failed("10.0.0.1", t0 + 300ms), 1) << "a success starts the count again";
}

}  // namespace
}  // namespace huddle::server
