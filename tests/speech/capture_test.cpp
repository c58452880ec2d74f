// SPDX-License-Identifier: MIT
/// @file
/// @brief The microphone path without a sound card: an ALSA PCM defined by a test configuration
///        (the `file` plugin reading a file of 16 kHz s16le audio in front of a `null` PCM) is
///        captured by io::AudioCapture exactly as a microphone would be, and the recogniser hears
///        commands through speech::LiveSpeech on its worker thread.
#include <gtest/gtest.h>

#include <condition_variable>
#include <cstdlib>
#include <fstream>
#include <mutex>

#include "core/director/commands.hpp"
#include "io/audio_capture.hpp"
#include "speech/live_speech.hpp"
#include "tests/support/speech_audio.hpp"

namespace director::speech {
namespace {

/// Writes the audio and an ALSA configuration naming it, and points this
/// process's ALSA at the configuration (before the first PCM is opened).
std::vector<std::int16_t> alsaFilePcm(const std::string& pcmName) {
  testing::Timeline t;
  t.place(testing::speak("fly like this"), 0.3);
  t.place(testing::speak("hold the head like this", "en-us+klatt2"), 2.5);
  t.pad(1.0);
  const std::string raw = testing::scratch("capture.raw");
  {
    std::ofstream out(raw, std::ios::binary);
    out.write(reinterpret_cast<const char*>(t.samples.data()),
              static_cast<std::streamsize>(t.samples.size() * 2));
  }
  const std::string conf = testing::scratch("alsa.conf");
  std::ofstream(conf) << "pcm." << pcmName << " {\n  type file\n  slave { pcm { type null } }\n"
                      << "  file \"/dev/null\"\n  infile \"" << raw << "\"\n  format \"raw\"\n}\n";
  ::setenv("ALSA_CONFIG_PATH", conf.c_str(), 1);
  return t.samples;
}

TEST(Capture, AnAlsaPcmIsCapturedSampleForSampleAndHeardByTheRecogniser) {
  const auto audio = alsaFilePcm("director_test");
  Status status;
  auto capture = io::AudioCapture::open("director_test", status);
  ASSERT_TRUE(capture) << status.toString();
  capture->limit(audio.size());

  auto recogniser = Recogniser::create({}, control::commandGrammar(), status);
  ASSERT_TRUE(recogniser) << status.toString();
  // The loop stand-in: posted tasks run on this thread, in order.
  std::mutex m;
  std::condition_variable cv;
  std::vector<std::function<void()>> posted;
  const auto post = [&](std::function<void()> f) {
    std::lock_guard lock(m);
    posted.push_back(std::move(f));
    cv.notify_all();
  };
  LiveSpeech live(std::move(recogniser), post, kTimeZero);
  std::vector<control::Utterance> heard;
  live.setHandler([&](const control::Utterance& u) { heard.push_back(u); });
  std::vector<std::int16_t> captured;
  bool finished = false;
  capture->start(
      [&](std::span<const std::int16_t> s, Instant) {
        captured.insert(captured.end(), s.begin(), s.end());
        live.push(s);
      },
      [&](Status why) {
        EXPECT_TRUE(why) << why.toString();
        live.finish([&] { finished = true; });
      });
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!finished) {
    std::vector<std::function<void()>> run;
    {
      std::unique_lock lock(m);
      ASSERT_TRUE(cv.wait_until(lock, deadline, [&] { return !posted.empty(); }))
          << "no utterance within 60 s";
      run.swap(posted);
    }
    for (auto& f : run) f();
  }
  capture->stop();
  ASSERT_EQ(captured.size(), audio.size());
  EXPECT_EQ(captured, audio);
  ASSERT_EQ(heard.size(), 2u);
  EXPECT_EQ(heard[0].text(), "fly like this");
  EXPECT_EQ(heard[1].text(), "hold the head like this");
  EXPECT_NEAR(toSeconds(heard[1].start), 2.5, 0.3);
  // A device that does not exist is an error that names it.
  EXPECT_FALSE(io::AudioCapture::open("no_such_pcm", status));
  EXPECT_NE(status.reason().find("no_such_pcm"), std::string_view::npos);
}

}  // namespace
}  // namespace director::speech
