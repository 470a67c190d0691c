#include "maxinfo/deep/render/episode_recorder.hpp"

#include <cmath>

#include "maxinfo/core/numeric_text.hpp"
#include "maxinfo/deep/envs/mujoco_env.hpp"
#include "maxinfo/deep/envs/registry.hpp"

namespace maxinfo::deep {

std::pair<int, int> parse_frame_size(const std::string& text, const std::string& key) {
  const auto x = text.find('x');
  auto fail = [&] {
    usage_fail(key +
               ": expected WIDTHxHEIGHT with even numbers from 2 to 4096 (e.g. 320x240), got '" +
               text + "'");
  };
  if (x == std::string::npos) fail();
  const auto w = core::parse_int64(text.substr(0, x));
  const auto h = core::parse_int64(text.substr(x + 1));
  if (!w || !h || *w < 2 || *h < 2 || *w > 4096 || *h > 4096 || *w % 2 != 0 || *h % 2 != 0) fail();
  return {static_cast<int>(*w), static_cast<int>(*h)};
}

const MujocoEnvironment* find_mujoco_environment(const Environment& env) {
  const Environment* e = &env;
  while (e != nullptr) {
    if (const auto* m = dynamic_cast<const MujocoEnvironment*>(e)) return m;
    const auto* w = dynamic_cast<const Wrapper*>(e);
    e = w != nullptr ? &w->inner() : nullptr;
  }
  return nullptr;
}

int video_camera_id(const MujocoEnvironment& env, const std::string& name,
                    const std::string& where) {
  if (name.empty()) {
    // the task's preferred view where its model has that camera (quadruped's "y")
    const std::string& preferred = environment_info(env.name()).video_camera;
    if (!preferred.empty() && mj_name2id(env.model(), mjOBJ_CAMERA, preferred.c_str()) >= 0)
      return camera_id(env.model(), preferred, where);
  }
  return camera_id(env.model(), name, where);
}

EpisodeRecorder::EpisodeRecorder(const Environment& env, const RecordingSettings& settings)
    : settings_(settings), ffmpeg_(find_ffmpeg()) {
  const MujocoEnvironment* m = find_mujoco_environment(env);
  if (m == nullptr)
    usage_fail("task '" + env.name() +
               "' has no MuJoCo model to render; videos are made of MuJoCo tasks only (maxinfo "
               "list envs)");
  camera_ = video_camera_id(*m, settings.camera, settings.camera_key + " " + settings.camera);
  fps_ = 1.0 / (m->model()->opt.timestep * env.physics_steps_per_step());
  renderer_ = std::make_unique<OffscreenRenderer>(m->model(), settings.width, settings.height);
}

EpisodeRecorder::~EpisodeRecorder() = default;

void EpisodeRecorder::begin(const std::filesystem::path& stem) {
  writer_ = std::make_unique<VideoWriter>(stem, settings_.width, settings_.height, fps_, ffmpeg_);
}

void EpisodeRecorder::frame(const Environment& env) {
  const MujocoEnvironment* m = find_mujoco_environment(env);
  writer_->add(renderer_->render(m->model(), m->data(), camera_));
}

std::filesystem::path EpisodeRecorder::end() {
  std::filesystem::path p = writer_->finish();
  writer_.reset();
  return p;
}

}  // namespace maxinfo::deep
