#pragma once
// One video from rendered frames: an H.264 MP4 through ffmpeg, or, where there is no ffmpeg,
// numbered PNG files in a folder. Nothing appears at the final name before finish(): the frames
// go to a temporary name beside it, removed if the writer is dropped unfinished.
#include <sys/types.h>
#include <cstdint>
#include <filesystem>
#include <string>

#include "maxinfo/deep/render/offscreen_renderer.hpp"

namespace maxinfo::deep {

/// How a video is stored.
enum class VideoFormat { mp4, png_frames };

/// The ffmpeg to encode with: $MAXINFO_FFMPEG when set (a path; empty means none), else `ffmpeg`
/// found on PATH; "" when there is none.
std::string find_ffmpeg();

/// The frame as an 8-bit RGB PNG, its image data in stored (uncompressed) deflate blocks.
std::string encode_png(const Frame& frame);

/// Writes one video of width × height frames at fps frames per second to stem + ".mp4" (ffmpeg
/// given) or into the folder stem/ as frame-00000.png, ... (ffmpeg empty).
class VideoWriter {
 public:
  /// width and height must be even for an MP4 (H.264's 4:2:0 sampling); Error otherwise.
  VideoWriter(std::filesystem::path stem, int width, int height, double fps, std::string ffmpeg);
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  /// Appends a frame (of the writer's size; Error otherwise).
  void add(const Frame& frame);
  /// Closes the video and moves it to its final name, replacing one there; returns that path.
  /// Throws Error with ffmpeg's message if encoding failed.
  std::filesystem::path finish();
  /// The format being written.
  VideoFormat format() const { return format_; }
  /// Frames added so far.
  std::int64_t frames() const { return frames_; }

 private:
  std::filesystem::path stem_, temporary_;
  int width_, height_;
  VideoFormat format_;
  std::int64_t frames_ = 0;
  pid_t child_ = -1;
  int pipe_ = -1;
  bool finished_ = false;
};

}  // namespace maxinfo::deep
