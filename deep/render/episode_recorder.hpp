#pragma once
// Videos of episodes of a MuJoCo task: the environment's state rendered after its reset and after
// every step (one frame per agent step), from one camera, into one VideoWriter per episode.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>

#include "maxinfo/deep/envs/environment.hpp"
#include "maxinfo/deep/render/offscreen_renderer.hpp"
#include "maxinfo/deep/render/video_writer.hpp"

namespace maxinfo::deep {

class MujocoEnvironment;

/// The frame size of text "WxH": W and H even, in [2, 4096]; UsageError naming `key` otherwise.
std::pair<int, int> parse_frame_size(const std::string& text, const std::string& key);

/// The MuJoCo task inside env's wrappers, or nullptr for a task without MuJoCo (gym tasks).
const MujocoEnvironment* find_mujoco_environment(const Environment& env);

/// What to record and how.
struct RecordingSettings {
  int width = 320, height = 240;
  std::string camera;  // a camera of the model; "" for its first (the free camera if none)
  std::string camera_key = "--camera";  // how an unknown camera's message names the setting
};

/// Records episodes of one environment. Makes its GL context at construction, so a machine that
/// cannot render fails before any work (RenderUnavailable); a task without MuJoCo, or an unknown
/// camera, is a UsageError.
/// camera_id of the named camera of env's model; with name empty, the task's video_camera
/// (EnvironmentInfo) where its model has that camera, else the model's first.
int video_camera_id(const MujocoEnvironment& env, const std::string& name,
                    const std::string& where);

class EpisodeRecorder {
 public:
  /// A recorder of env's frames; ffmpeg from find_ffmpeg() (none: PNG frames).
  EpisodeRecorder(const Environment& env, const RecordingSettings& settings);
  ~EpisodeRecorder();

  /// Starts a video at stem (stem.mp4, or the folder stem/ of PNG frames).
  void begin(const std::filesystem::path& stem);
  /// Adds env's current state as a frame of the video begun.
  void frame(const Environment& env);
  /// Finishes the video begun and returns its path.
  std::filesystem::path end();
  /// The format the videos are written in.
  VideoFormat format() const {
    return ffmpeg_.empty() ? VideoFormat::png_frames : VideoFormat::mp4;
  }
  /// Frames per second: one frame per agent step of timestep × physics steps per step.
  double fps() const { return fps_; }
  /// The GL context's platform and renderer.
  const std::string& description() const { return renderer_->description(); }

 private:
  RecordingSettings settings_;
  std::string ffmpeg_;
  int camera_ = -1;
  double fps_ = 0.0;
  std::unique_ptr<OffscreenRenderer> renderer_;
  std::unique_ptr<VideoWriter> writer_;
};

}  // namespace maxinfo::deep
