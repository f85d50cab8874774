// Tests of the training progress line (training/train/training_progress.h).
#include "training/train/training_progress.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace t2mx::train {
namespace {

std::string read_all(std::FILE* file) {
  std::rewind(file);
  std::string text;
  char buffer[512];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof(buffer), file)) > 0) text.append(buffer, n);
  return text;
}

TEST(TrainingProgress, DurationsPrintAsMinutesOrHours) {
  EXPECT_EQ(TrainingProgress::format_duration(0), "0:00");
  EXPECT_EQ(TrainingProgress::format_duration(153), "2:33");
  EXPECT_EQ(TrainingProgress::format_duration(3723), "1:02:03");
}

TEST(TrainingProgress, PlainModeWritesWholeLinesWithRateAndEta) {
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  {
    TrainingProgress progress(0, 10, TrainingProgress::Mode::kPlain, 0.0, file);
    for (int step = 1; step <= 10; ++step) progress.update(step, "loss 0.5");
    progress.message("step 10: val loss 0.4");
  }
  const std::string text = read_all(file);
  std::fclose(file);
  EXPECT_EQ(text.find('\r'), std::string::npos);
  EXPECT_EQ(text.find('\033'), std::string::npos);
  EXPECT_NE(text.find("10/10"), std::string::npos);
  EXPECT_NE(text.find("step/s"), std::string::npos);
  EXPECT_NE(text.find("ETA"), std::string::npos);
  EXPECT_NE(text.find("loss 0.5"), std::string::npos);
  EXPECT_NE(text.find("val loss 0.4\n"), std::string::npos);
}

TEST(TrainingProgress, TerminalModeRedrawsOneLine) {
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  {
    TrainingProgress progress(0, 4, TrainingProgress::Mode::kTerminal, 10.0, file);
    for (int step = 1; step <= 4; ++step) progress.update(step, "loss 1");
  }
  const std::string text = read_all(file);
  std::fclose(file);
  EXPECT_NE(text.find("\r\033[K[#####"), std::string::npos);
  EXPECT_NE(text.find("[####################] 4/4"), std::string::npos);
  EXPECT_EQ(text.back(), '\n');
}

TEST(TrainingProgress, QuietModeWritesNothing) {
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  {
    TrainingProgress progress(0, 4, TrainingProgress::Mode::kQuiet, 0.0, file);
    progress.update(1, "x");
    progress.message("y");
  }
  EXPECT_EQ(read_all(file), "");
  std::fclose(file);
}

}  // namespace
}  // namespace t2mx::train
