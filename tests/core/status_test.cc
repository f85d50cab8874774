#include "runtime/core/status.h"
#include "runtime/core/result.h"

#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <string>
#include <type_traits>

namespace t2mx {
namespace {

// `status.ok()` must not compile: with a static ok() factory it would be an always-true check
// (a bug this project once had). Instances are tested with is_ok().
template <class T, class = void>
struct HasOkMember : std::false_type {};
template <class T>
struct HasOkMember<T, std::void_t<decltype(std::declval<const T&>().ok())>> : std::true_type {};
static_assert(!HasOkMember<Status>::value, "Status must have no ok(): use is_ok() / success()");
static_assert(HasOkMember<Result<int>>::value, "Result<T>::ok() is the instance check");

TEST(Status, DefaultIsOkWithEmptyMessage) {
  Status s;
  EXPECT_TRUE(s.is_ok());
  EXPECT_TRUE(Status::success().is_ok());
  EXPECT_STREQ(s.message(), "");
  EXPECT_EQ(s.code(), StatusCode::kOk);
}

TEST(Status, ErrorCarriesCodeAndFormattedMessage) {
  Status s = Status::error(StatusCode::kInvalidFile, "field %s: %d", "gpt.n_layer", 7);
  EXPECT_FALSE(s.is_ok());
  EXPECT_EQ(s.code(), StatusCode::kInvalidFile);
  EXPECT_STREQ(s.message(), "field gpt.n_layer: 7");
  EXPECT_STREQ(status_code_name(s.code()), "invalid_file");
}

TEST(Status, ErrorWithOkCodeBecomesInternal) {
  EXPECT_EQ(Status::error(StatusCode::kOk, "x").code(), StatusCode::kInternal);
}

TEST(Status, LongMessageIsTruncatedNotOverflowed) {
  std::string long_text(1000, 'x');
  Status s = Status::error(StatusCode::kInternal, "%s", long_text.c_str());
  EXPECT_EQ(std::strlen(s.message()), Status::kMessageCapacity - 1);
}

// A long path used to push the reason past the buffer's end ("cannot open '/very/long...").
TEST(Status, LongPathKeepsTheStartOfThePathAndTheReason) {
  const std::string path = "/data/" + std::string(600, 'd') + "/motion.npz";
  Status s = Status::error(StatusCode::kNotFound, "cannot open '%s': No such file or directory",
                           path.c_str());
  const std::string message = s.message();
  EXPECT_LT(message.size(), Status::kMessageCapacity);
  EXPECT_EQ(message.rfind("cannot open '/data/dd", 0), 0u) << message;
  EXPECT_NE(message.find("..."), std::string::npos) << message;
  EXPECT_NE(message.find("/motion.npz': No such file or directory"), std::string::npos) << message;
}

TEST(Status, LongContextKeepsTheInnerReason) {
  const std::string path = std::string(400, 'p') + ".t2mx";
  Status s = Status::error(StatusCode::kInvalidFile, "gpt.block_size: 9000, expected <= 4097")
                 .with_context("%s", path.c_str());
  const std::string message = s.message();
  EXPECT_EQ(message.rfind("ppp", 0), 0u);
  EXPECT_NE(message.find(".t2mx: gpt.block_size: 9000, expected <= 4097"), std::string::npos)
      << message;
}

TEST(Status, WithContextPrefixesTheMessage) {
  Status s = Status::error(StatusCode::kNotFound, "no such key").with_context("file %s", "a.t2mx");
  EXPECT_STREQ(s.message(), "file a.t2mx: no such key");
  EXPECT_EQ(s.code(), StatusCode::kNotFound);
  EXPECT_TRUE(Status::success().with_context("ignored").is_ok());
}

Result<int> parse_positive(int x) {
  if (x <= 0) return Status::error(StatusCode::kOutOfRange, "x=%d", x);
  return x * 2;
}

Status use_assign_or_return(int x, int* out) {
  T2MX_ASSIGN_OR_RETURN(int v, parse_positive(x));
  *out = v;
  return Status::success();
}

TEST(Result, HoldsValueOrStatus) {
  Result<int> good = parse_positive(4);
  ASSERT_TRUE(good.ok());
  EXPECT_EQ(good.value(), 8);
  Result<int> bad = parse_positive(-1);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), StatusCode::kOutOfRange);
  EXPECT_STREQ(bad.status().message(), "x=-1");
}

TEST(Result, AssignOrReturnPropagatesErrors) {
  int out = 0;
  EXPECT_TRUE(use_assign_or_return(3, &out).is_ok());
  EXPECT_EQ(out, 6);
  Status s = use_assign_or_return(0, &out);
  EXPECT_EQ(s.code(), StatusCode::kOutOfRange);
  EXPECT_EQ(out, 6);
}

TEST(Result, MovesOwningValues) {
  Result<std::unique_ptr<int>> r(std::make_unique<int>(5));
  ASSERT_TRUE(r.ok());
  std::unique_ptr<int> p = std::move(r).value();
  EXPECT_EQ(*p, 5);
}

TEST(Result, MadeFromOkStatusIsAnError) {
  Result<int> r(Status::success());
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInternal);
}

}  // namespace
}  // namespace t2mx
