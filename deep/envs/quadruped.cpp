#include "maxinfo/deep/envs/quadruped.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <system_error>
#include <utility>

#include "maxinfo/core/error.hpp"
#include "maxinfo/deep/envs/rewards.hpp"

namespace maxinfo::deep {
namespace {

// dm_control's quadruped.py: time limit, control step, the two tasks' speeds.
constexpr double kTimeLimit = 20.0;
constexpr double kControlTimestep = 0.02;
constexpr double kWalkSpeed = 0.5;
constexpr double kRunSpeed = 5.0;
// _find_non_contacting_height: 1 cm steps up from 0, at most 10000 tries.
constexpr double kHeightStep = 0.01;
constexpr int kMaxHeightAttempts = 10000;
// Row-major 3x3 xmat entry zz.
constexpr int kZZ = 8;

// ---------------------------------------------------------------------------- XML text scan

constexpr std::size_t npos = std::string::npos;

// One element of an XML text: its span from '<' of the start tag to past the end tag.
struct XmlElement {
  std::string tag, name;
  std::size_t begin = 0, end = 0;
  std::size_t tag_end = 0;                         // just past the tag name in the start tag
  std::size_t size_begin = npos, size_end = npos;  // the size attribute's value, if any
};

// 1-based line of offset at in text.
int line_of(const std::string& text, std::size_t at) {
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
}

[[noreturn]] void malformed(const std::string& text, std::size_t at, const std::string& file,
                            const std::string& what) {
  usage_fail("env.model '" + file +
             "': cannot edit it as dm_control's quadruped make_model does: " + what + " at line " +
             std::to_string(line_of(text, at)));
}

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r';
}

bool is_name_char(char c) {
  return !is_space(c) && c != '/' && c != '>' && c != '=' && c != '<' && c != '"' && c != '\'';
}

// Reads the start tag at text[at] == '<' into e; returns the offset past it; *empty tells '/>'.
std::size_t read_start_tag(const std::string& text, std::size_t at, const std::string& file,
                           XmlElement& e, bool* empty) {
  std::size_t i = at + 1;
  while (i < text.size() && is_name_char(text[i])) ++i;
  if (i == at + 1) malformed(text, at, file, "a '<' without a tag name");
  e.tag = text.substr(at + 1, i - at - 1);
  e.begin = at;
  e.tag_end = i;
  while (true) {
    while (i < text.size() && is_space(text[i])) ++i;
    if (i >= text.size()) malformed(text, at, file, "an unterminated <" + e.tag + "> tag");
    if (text[i] == '>' || text.compare(i, 2, "/>") == 0) {
      *empty = text[i] == '/';
      return i + (*empty ? 2 : 1);
    }
    const std::size_t name_begin = i;
    while (i < text.size() && is_name_char(text[i])) ++i;
    const std::string attribute = text.substr(name_begin, i - name_begin);
    while (i < text.size() && is_space(text[i])) ++i;
    if (attribute.empty() || i >= text.size() || text[i] != '=') {
      malformed(text, name_begin, file, "an attribute without a value in <" + e.tag + ">");
    }
    ++i;
    while (i < text.size() && is_space(text[i])) ++i;
    const char quote = i < text.size() ? text[i] : '\0';
    const std::size_t close = (quote == '"' || quote == '\'') ? text.find(quote, i + 1) : npos;
    if (close == npos) malformed(text, i, file, "an unquoted or unterminated attribute value");
    if (attribute == "name") e.name = text.substr(i + 1, close - i - 1);
    if (attribute == "size") e.size_begin = i + 1, e.size_end = close;
    i = close + 1;
  }
}

// Where the markup at text[at] == '<' that is no element (comment, declaration, CDATA) ends;
// npos when it is a tag.
std::size_t skip_non_element(const std::string& text, std::size_t at, const std::string& file) {
  struct Markup {
    const char* open;
    const char* close;
    const char* what;
  };
  constexpr std::array<Markup, 4> kMarkup{{{"<!--", "-->", "comment"},
                                           {"<?", "?>", "processing instruction"},
                                           {"<![CDATA[", "]]>", "CDATA section"},
                                           {"<!", ">", "declaration"}}};
  for (const Markup& k : kMarkup) {
    if (text.compare(at, std::strlen(k.open), k.open) != 0) continue;
    const std::size_t close = text.find(k.close, at + std::strlen(k.open));
    if (close == npos) malformed(text, at, file, std::string("an unterminated ") + k.what);
    return close + std::strlen(k.close);
  }
  return npos;
}

// Every element of text, in the order of their start tags; UsageError when tags do not balance.
std::vector<XmlElement> scan_elements(const std::string& text, const std::string& file) {
  std::vector<XmlElement> elements;
  std::vector<std::size_t> open;  // indices into elements
  std::size_t i = text.find('<');
  while (i != npos) {
    if (std::size_t past = skip_non_element(text, i, file); past != npos) {
      i = text.find('<', past);
      continue;
    }
    if (text.compare(i, 2, "</") == 0) {
      const std::size_t close = text.find('>', i);
      if (close == npos) malformed(text, i, file, "an unterminated end tag");
      std::size_t n = i + 2;
      while (n < close && is_name_char(text[n])) ++n;
      const std::string tag = text.substr(i + 2, n - i - 2);
      if (open.empty()) malformed(text, i, file, "an end tag </" + tag + "> with no open element");
      if (elements[open.back()].tag != tag) {
        malformed(text, i, file,
                  "an end tag </" + tag + "> where <" + elements[open.back()].tag + "> is open");
      }
      elements[open.back()].end = close + 1;
      open.pop_back();
      i = text.find('<', close + 1);
      continue;
    }
    XmlElement e;
    bool empty = false;
    const std::size_t past = read_start_tag(text, i, file, e, &empty);
    if (empty) e.end = past;
    elements.push_back(std::move(e));
    if (!empty) open.push_back(elements.size() - 1);
    i = text.find('<', past);
  }
  if (!open.empty()) {
    malformed(text, elements[open.back()].begin, file,
              "<" + elements[open.back()].tag + "> is never closed");
  }
  return elements;
}

// A replacement of text[begin, end).
struct TextEdit {
  std::size_t begin, end;
  std::string with;
};

// text with the edits applied; an edit inside an earlier one's span is dropped with it.
std::string apply_edits(const std::string& text, std::vector<TextEdit> edits) {
  std::sort(edits.begin(), edits.end(),
            [](const TextEdit& a, const TextEdit& b) { return a.begin < b.begin; });
  std::string out;
  std::size_t at = 0;
  for (const TextEdit& e : edits) {
    if (e.begin < at) continue;
    out.append(text, at, e.begin - at);
    out += e.with;
    at = e.end;
  }
  out.append(text, at, npos);
  return out;
}

// x in the shortest text that reads back as x (10 → "10", 2.5 → "2.5", .003 → "0.003").
std::string number_text(double x) {
  std::array<char, 32> buf{};
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), x);
  return ec == std::errc() ? std::string(buf.data(), end) : std::to_string(x);
}

}  // namespace

std::string quadruped_walk_run_xml(const std::string& text, double floor_size,
                                   const std::string& file) {
  const std::vector<XmlElement> elements = scan_elements(text, file);
  std::vector<TextEdit> edits;
  // make_model sets the floor's size
  const auto floor = std::find_if(elements.begin(), elements.end(), [](const XmlElement& e) {
    return e.tag == "geom" && e.name == "floor";
  });
  if (floor == elements.end()) {
    usage_fail("env.model '" + file + "': lacks geom 'floor' (dm_control's quadruped make_model " +
               "sets its size)");
  }
  const std::string size = number_text(floor_size) + " " + number_text(floor_size) + " .5";
  if (floor->size_begin != npos) {
    edits.push_back({floor->size_begin, floor->size_end, size});
  } else {
    edits.push_back({floor->tag_end, floor->tag_end, " size=\"" + size + "\""});
  }
  // walk and run drop the walls, the ball, the target and the terrain geom: all, or none as ours
  constexpr std::array<std::pair<const char*, const char*>, 7> kRemoved{{{"geom", "wall_px"},
                                                                         {"geom", "wall_py"},
                                                                         {"geom", "wall_nx"},
                                                                         {"geom", "wall_ny"},
                                                                         {"body", "ball"},
                                                                         {"site", "target"},
                                                                         {"geom", "terrain"}}};
  std::string missing;
  int found = 0;
  for (const auto& [tag, name] : kRemoved) {
    const std::size_t before = edits.size();
    for (const XmlElement& e : elements) {
      if (e.tag == tag && e.name == name) edits.push_back({e.begin, e.end, ""});
    }
    if (edits.size() > before) {
      ++found;
    } else {
      missing += (missing.empty() ? "" : ", ") + std::string(tag) + " '" + name + "'";
    }
  }
  if (found > 0 && !missing.empty()) {
    usage_fail("env.model '" + file + "': dm_control's quadruped make_model removes geoms " +
               "wall_px, wall_py, wall_nx, wall_ny, body ball, site target and geom terrain, " +
               "and this file has some of them but not " + missing + " (it must hold all or none)");
  }
  // and every rangefinder sensor
  for (const XmlElement& e : elements) {
    if (e.tag == "rangefinder") edits.push_back({e.begin, e.end, ""});
  }
  return apply_edits(text, std::move(edits));
}

ModelPtr load_quadruped_model(const std::string& file, double floor_size) {
  namespace fs = std::filesystem;
  if (fs::is_directory(file)) {
    usage_fail("MuJoCo model '" + file + "': is a folder, expected an MJCF (.xml) file");
  }
  std::ifstream in(file, std::ios::binary);
  if (!fs::is_regular_file(file) || !in) usage_fail("MuJoCo model '" + file + "': no such file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string edited = quadruped_walk_run_xml(buffer.str(), floor_size, file);
  // MuJoCo 2.2.2 looks the main file up in the VFS by its name without folders and everything
  // else (includes) first there, then on disk in the main file's folder: a name of our own
  // beside file keeps the includes' folder and cannot shadow an include
  struct VfsDeleter {
    void operator()(mjVFS* v) const {
      mj_deleteVFS(v);
      delete v;
    }
  };
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  const std::string name = (fs::path(file).parent_path() / "maxinfo-quadruped-edited.xml").string();
  if (edited.empty() ||
      mj_makeEmptyFileVFS(vfs.get(), name.c_str(), static_cast<int>(edited.size())) != 0) {
    fail("MuJoCo model '" + file + "': could not hold the edited text in a MuJoCo VFS");
  }
  std::memcpy(vfs->filedata[vfs->nfile - 1], edited.data(), edited.size());
  std::array<char, 1000> err{};
  mjModel* m = mj_loadXML(name.c_str(), vfs.get(), err.data(), static_cast<int>(err.size()));
  if (m == nullptr) {
    usage_fail("MuJoCo could not load '" + file + "' (after dm_control's quadruped make_model " +
               "edits): " + std::string(err.data()));
  }
  return ModelPtr(m, [](const mjModel* p) { mj_deleteModel(const_cast<mjModel*>(p)); });
}

// ---------------------------------------------------------------------------- the task

QuadrupedMove::Layout QuadrupedMove::layout_of(const ModelPtr& model, const std::string& file) {
  Layout l;
  if (!model) return l;  // the base refuses a null model
  const mjModel* m = model.get();
  // dm_control's compute_n_steps and step limit (time limit / control step, counted up to)
  const double ts = m->opt.timestep;
  const double ratio = kControlTimestep / ts;
  if (!(ts > 0.0) || ratio < 1.0 || std::abs(ratio - std::round(ratio)) > 1e-8) {
    usage_fail("env.model '" + file + "': the quadruped tasks' control step of 0.02 s must be " +
               "an integer multiple of the model's timestep " + number_text(ts));
  }
  l.n_sub_steps = static_cast<int>(std::lround(ratio));
  l.step_limit = static_cast<int>(std::ceil(kTimeLimit / (ts * l.n_sub_steps)));
  Eigen::Index hinges = 0, sensors = 0;
  for (int j = 0; j < m->njnt; ++j) hinges += m->jnt_type[j] == mjJNT_HINGE;
  for (int s = 0; s < m->nsensor; ++s) {
    const int type = m->sensor_type[s];
    if (type == mjSENS_GYRO || type == mjSENS_ACCELEROMETER || type == mjSENS_FORCE ||
        type == mjSENS_TORQUE) {
      sensors += m->sensor_dim[s];
    }
  }
  l.obs_dim = 2 * hinges + m->na + 3 + 1 + sensors;
  return l;
}

QuadrupedMove::QuadrupedMove(ModelPtr model, std::string model_file, std::string name,
                             double desired_speed)
    : QuadrupedMove(layout_of(model, model_file), model, model_file, std::move(name),
                    desired_speed) {}

QuadrupedMove::QuadrupedMove(const Layout& layout, ModelPtr model, std::string model_file,
                             std::string name, double desired_speed)
    : MujocoEnvironment(std::move(name), std::move(model), std::move(model_file),
                        {.joints = {"root"}, .bodies = {"torso"}, .sensors = {"velocimeter"}},
                        layout.obs_dim, layout.n_sub_steps, layout.step_limit),
      speed_(desired_speed) {
  const mjModel* m = this->model();
  const int root = object_id(m, mjOBJ_JOINT, "root");
  const int velocimeter = object_id(m, mjOBJ_SENSOR, "velocimeter");
  if (m->jnt_type[root] != mjJNT_FREE || m->sensor_dim[velocimeter] != 3) {
    usage_fail("env.model '" + this->model_file() + "' cannot serve task " + this->name() +
               ": joint 'root' must be a free joint and sensor 'velocimeter' 3-dimensional");
  }
  root_qpos_ = m->jnt_qposadr[root];
  torso_body_ = object_id(m, mjOBJ_BODY, "torso");
  velocimeter_adr_ = m->sensor_adr[velocimeter];
  for (int j = 0; j < m->njnt; ++j) {
    if (m->jnt_type[j] != mjJNT_HINGE) continue;
    hinge_qpos_.push_back(m->jnt_qposadr[j]);
    hinge_dof_.push_back(m->jnt_dofadr[j]);
  }
  for (int s = 0; s < m->nsensor; ++s) {
    const int type = m->sensor_type[s];
    std::vector<int>* into = nullptr;
    if (type == mjSENS_GYRO || type == mjSENS_ACCELEROMETER) into = &imu_index_;
    if (type == mjSENS_FORCE || type == mjSENS_TORQUE) into = &force_torque_index_;
    for (int k = 0; into != nullptr && k < m->sensor_dim[s]; ++k) {
      into->push_back(m->sensor_adr[s] + k);
    }
  }
}

double QuadrupedMove::torso_upright() const {
  return data()->xmat[9 * torso_body_ + kZZ];
}

Eigen::Vector3d QuadrupedMove::torso_velocity() const {
  return Eigen::Map<const Eigen::Vector3d>(data()->sensordata + velocimeter_adr_);
}

double QuadrupedMove::upright_factor() const {
  // dm_control's _upright_reward with deviation_angle 0: cos 0 = 1, margin 1 + 1
  return tolerance(torso_upright(), 1.0, std::numeric_limits<double>::infinity(), 2.0,
                   Sigmoid::linear, 0.0);
}

double QuadrupedMove::move_factor() const {
  return tolerance(torso_velocity()[0], speed_, std::numeric_limits<double>::infinity(), speed_,
                   Sigmoid::linear, 0.5);
}

double QuadrupedMove::reward() const {
  return upright_factor() * move_factor();
}

void QuadrupedMove::initialize_episode(core::Rng& rng) {
  std::array<double, 4> orientation{};
  double norm = 0.0;
  for (double& q : orientation) {
    q = core::standard_normal(rng);
    norm += q * q;
  }
  norm = std::sqrt(norm);
  for (double& q : orientation) q /= norm;
  find_non_contacting_height(orientation.data());
}

void QuadrupedMove::find_non_contacting_height(const double* orientation) {
  const mjModel* m = model();
  mjData* d = mutable_data();
  // dm_control: each try is a reset_context (mj_resetData and a forward pass, the root placed,
  // a forward pass; actuation disabled there, which changes nothing here: ctrl, act and every
  // actuator length are 0 with the hinges at 0, so the servos' affine bias is 0 too)
  double z = 0.0;
  int attempts = 0;
  int contacts = 1;
  while (contacts > 0) {
    mj_resetData(m, d);
    mj_forward(m, d);
    d->qpos[root_qpos_] = 0.0;
    d->qpos[root_qpos_ + 1] = 0.0;
    d->qpos[root_qpos_ + 2] = z;
    for (int k = 0; k < 4; ++k) d->qpos[root_qpos_ + 3 + k] = orientation[k];
    mj_forward(m, d);
    contacts = d->ncon;
    z += kHeightStep;
    if (++attempts > kMaxHeightAttempts) {
      fail(name() + ": found no contact-free height for the initial orientation");
    }
  }
}

Eigen::VectorXd QuadrupedMove::observation() const {
  const mjModel* m = model();
  const mjData* d = data();
  Eigen::VectorXd obs(observation_spec().size());
  Eigen::Index k = 0;
  // egocentric_state: hinge qpos, hinge qvel, act
  for (int adr : hinge_qpos_) obs[k++] = d->qpos[adr];
  for (int adr : hinge_dof_) obs[k++] = d->qvel[adr];
  for (int i = 0; i < m->na; ++i) obs[k++] = d->act[i];
  // torso_velocity, torso_upright, imu, force_torque
  for (int i = 0; i < 3; ++i) obs[k++] = d->sensordata[velocimeter_adr_ + i];
  obs[k++] = torso_upright();
  for (int adr : imu_index_) obs[k++] = d->sensordata[adr];
  for (int adr : force_torque_index_) obs[k++] = std::asinh(d->sensordata[adr]);
  return obs;
}

// ---------------------------------------------------------------------------- registry

std::vector<EnvironmentEntry> quadruped_entries() {
  auto entry = [](const char* name, const char* source, const char* reward, double speed) {
    return EnvironmentEntry{
        .info = {.name = name,
                 .source = source,
                 .reward = reward,
                 .asset = "quadruped.xml",
                 .default_action_repeat = 2,
                 .video_camera = "y"},
        .make =
            [name = std::string(name), speed](ModelPtr m, std::string f) {
              return std::make_unique<QuadrupedMove>(std::move(m), std::move(f), name, speed);
            },
        .load =
            [speed](const std::string& f) { return load_quadruped_model(f, kTimeLimit * speed); }};
  };
  return {entry("quadruped-walk", "dm_control quadruped walk",
                "(1 + torso zz)/2 · tolerance(torso v_x, (.5, ∞), margin .5, linear, value .5)",
                kWalkSpeed),
          entry("quadruped-run", "dm_control quadruped run",
                "(1 + torso zz)/2 · tolerance(torso v_x, (5, ∞), margin 5, linear, value .5)",
                kRunSpeed)};
}

}  // namespace maxinfo::deep
