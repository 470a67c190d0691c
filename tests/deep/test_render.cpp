// What deep/render does without a GL context: the PNG encoding (decoded here by an independent
// reader of its chunks, CRCs, stored deflate blocks and Adler-32), the frame-size and camera
// lookups, and finding the MuJoCo task inside wrappers. Rendering itself is tested end to end by
// `maxinfo deep eval --video` (test_cli_deep: CliDeepVideo.*), outside the sanitizer build.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "maxinfo/core/error.hpp"
#include "maxinfo/deep/envs/mujoco_env.hpp"
#include "maxinfo/deep/envs/registry.hpp"
#include "maxinfo/deep/render/episode_recorder.hpp"
#include "maxinfo/deep/render/video_writer.hpp"

namespace maxinfo::deep {
namespace {

using ::testing::HasSubstr;

std::uint32_t be32(const std::string& s, std::size_t at) {
  return (static_cast<std::uint32_t>(static_cast<std::uint8_t>(s[at])) << 24) |
         (static_cast<std::uint32_t>(static_cast<std::uint8_t>(s[at + 1])) << 16) |
         (static_cast<std::uint32_t>(static_cast<std::uint8_t>(s[at + 2])) << 8) |
         static_cast<std::uint32_t>(static_cast<std::uint8_t>(s[at + 3]));
}

// CRC-32 bit by bit (no table), as the PNG specification defines it.
std::uint32_t slow_crc(const std::string& s) {
  std::uint32_t c = 0xFFFFFFFFU;
  for (char ch : s) {
    c ^= static_cast<std::uint8_t>(ch);
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320U & (0U - (c & 1U)));
  }
  return ~c;
}

// Decodes a PNG of stored deflate blocks into RGB rows; fails the test on any inconsistency.
Frame decode_stored_png(const std::string& png) {
  Frame f;
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  std::string idat;
  for (std::size_t at = 8; at < png.size();) {
    const std::uint32_t len = be32(png, at);
    const std::string type = png.substr(at + 4, 4), data = png.substr(at + 8, len);
    EXPECT_EQ(be32(png, at + 8 + len), slow_crc(type + data)) << type;
    if (type == "IHDR") {
      f.width = static_cast<int>(be32(data, 0));
      f.height = static_cast<int>(be32(data, 4));
      EXPECT_EQ(data.substr(8), std::string("\x08\x02\x00\x00\x00", 5));
    } else if (type == "IDAT") {
      idat += data;
    }
    at += 12 + len;
  }
  EXPECT_EQ(static_cast<std::uint8_t>(idat[0]), 0x78);
  std::string raw;
  std::size_t at = 2;
  for (bool last = false; !last;) {
    last = (idat[at] & 1) != 0;
    EXPECT_EQ(idat[at] & 6, 0);  // BTYPE 00: stored
    const auto len = static_cast<std::size_t>(static_cast<std::uint8_t>(idat[at + 1]) |
                                              (static_cast<std::uint8_t>(idat[at + 2]) << 8));
    const auto nlen = static_cast<std::size_t>(static_cast<std::uint8_t>(idat[at + 3]) |
                                               (static_cast<std::uint8_t>(idat[at + 4]) << 8));
    EXPECT_EQ(len ^ nlen, 0xFFFFU);
    raw += idat.substr(at + 5, len);
    at += 5 + len;
  }
  std::uint32_t a = 1, b = 0;
  for (unsigned char c : raw) {
    a = (a + c) % 65521U;
    b = (b + a) % 65521U;
  }
  EXPECT_EQ(be32(idat, at), (b << 16) | a);
  const std::size_t row = 3 * static_cast<std::size_t>(f.width);
  EXPECT_EQ(raw.size(), (row + 1) * static_cast<std::size_t>(f.height));
  for (int y = 0; y < f.height; ++y) {
    EXPECT_EQ(raw[static_cast<std::size_t>(y) * (row + 1)], '\0');  // filter 0
    const std::string r = raw.substr(static_cast<std::size_t>(y) * (row + 1) + 1, row);
    f.rgb.insert(f.rgb.end(), r.begin(), r.end());
  }
  return f;
}

TEST(Render, PngFramesDecodeToTheirPixels) {
  // 200 x 120 rows take 72120 bytes: two stored blocks
  Frame f{200, 120, {}};
  for (int i = 0; i < 200 * 120 * 3; ++i) f.rgb.push_back(static_cast<std::uint8_t>(i * 7 % 251));
  const Frame back = decode_stored_png(encode_png(f));
  EXPECT_EQ(back.width, 200);
  EXPECT_EQ(back.height, 120);
  EXPECT_EQ(back.rgb, f.rgb);
  const Frame one{1, 1, {255, 0, 9}};
  EXPECT_EQ(decode_stored_png(encode_png(one)).rgb, one.rgb);
}

TEST(Render, FrameSizesAreEvenAndBounded) {
  EXPECT_EQ(parse_frame_size("320x240", "--size"), std::make_pair(320, 240));
  for (const char* bad : {"85x84", "84", "0x2", "84x-2", "8194x2", "axb", "84x84x3"}) {
    try {
      parse_frame_size(bad, "--size");
      ADD_FAILURE() << bad << " accepted";
    } catch (const UsageError& e) {
      EXPECT_THAT(e.what(), HasSubstr(std::string("--size: expected WIDTHxHEIGHT with even "
                                                  "numbers from 2 to 4096 (e.g. 320x240), got '") +
                                      bad + "'"));
    }
  }
}

TEST(Render, CamerasAndTheMujocoTaskInsideWrappersAreFound) {
  const auto env = std::make_unique<ActionRepeat>(make_environment("cartpole-swingup", ""), 2);
  const MujocoEnvironment* m = find_mujoco_environment(*env);
  ASSERT_NE(m, nullptr);
  // dm_control's cartpole cameras, the first the default
  EXPECT_EQ(camera_id(m->model(), "", "--camera"), 0);
  EXPECT_EQ(camera_id(m->model(), "lookatcart", "--camera lookatcart"), 1);
  try {
    camera_id(m->model(), "side", "--camera side");
    ADD_FAILURE() << "an unknown camera accepted";
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--camera side: the model has no such camera; its cameras: "
                                    "fixed, lookatcart"));
  }
  // every built-in MuJoCo task has a camera
  for (const std::string& name : environment_names()) {
    const auto task = make_environment(name, "");
    if (const MujocoEnvironment* t = find_mujoco_environment(*task)) {
      EXPECT_GE(t->model()->ncam, 1) << name;
    }
  }
  EXPECT_EQ(find_mujoco_environment(*make_environment("pendulum", "")), nullptr);
}

// A video's default camera: the task's view where the registry names one (quadruped's "y",
// dm_control's camera 2, the one pixel-based agents train on), else the model's first.
TEST(Render, TheDefaultVideoCameraIsTheTasks) {
  const auto quadruped = make_environment("quadruped-run", "");
  const MujocoEnvironment& q = dynamic_cast<const MujocoEnvironment&>(*quadruped);
  EXPECT_EQ(video_camera_id(q, "", "--camera"), 2);
  EXPECT_EQ(video_camera_id(q, "global", "--camera global"), 0);
  const auto walker = make_environment("walker-walk", "");
  EXPECT_EQ(video_camera_id(dynamic_cast<const MujocoEnvironment&>(*walker), "", "--camera"), 0);
}

}  // namespace
}  // namespace maxinfo::deep
