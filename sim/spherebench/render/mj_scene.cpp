#include "spherebench/render/mj_scene.h"

#include <array>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <set>
#include <vector>

#include "spherebench/core/common/error.h"
#include "spherebench/core/io/yaml_reader.h"
#include "spherebench/render/procedural_texture.h"

namespace sb::sim {
namespace {

// Adds `name` with `bytes` to the VFS; false on MuJoCo's refusal.
bool add_file(mjVFS* vfs, const std::string& name, const std::vector<uchar>& bytes) {
  if (mj_makeEmptyFileVFS(vfs, name.c_str(), static_cast<int>(bytes.size())) != 0) return false;
  const int i = mj_findFileVFS(vfs, name.c_str());
  std::memcpy(vfs->filedata[i], bytes.data(), bytes.size());
  return true;
}

// The scene's MJCF with the rig's mocap body added when the scene does not declare it.
std::string with_rig_body(const std::string& xml) {
  if (xml.find(std::string("\"") + MjScene::kRigBodyName + "\"") != std::string::npos) return xml;
  static const std::regex worldbody_re(R"(<worldbody\s*>)");
  std::smatch m;
  if (!std::regex_search(xml, m, worldbody_re)) return xml;  // MuJoCo reports the malformed model
  const std::size_t at = static_cast<std::size_t>(m.position(0) + m.length(0));
  return xml.substr(0, at) + "<body name=\"" + MjScene::kRigBodyName + "\" mocap=\"true\"/>" + xml.substr(at);
}

MjScene load(const std::string& original_xml, const std::string& name, const std::string& source) {
  const std::string xml = with_rig_body(original_xml);
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  std::vector<uchar> xml_bytes(xml.begin(), xml.end());
  bool ok = add_file(&vfs, name, xml_bytes);
  // Procedural textures referenced by the model.
  const std::regex tex_re(R"(proc_(\d+)(?:_(\d+)_(\d+)_(\d+))?\.png)");
  std::set<std::string> done;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), tex_re); ok && it != std::sregex_iterator(); ++it) {
    const std::smatch& m = *it;
    if (!done.insert(m.str(0)).second) continue;
    const std::uint64_t seed = std::stoull(m.str(1));
    cv::Vec3f tint(1.0f, 1.0f, 1.0f);
    if (m[2].matched) tint = cv::Vec3f(std::stof(m.str(4)) / 100.0f, std::stof(m.str(3)) / 100.0f, std::stof(m.str(2)) / 100.0f);
    std::vector<uchar> png;
    cv::imencode(".png", make_procedural_texture(512, seed, tint), png);
    ok = add_file(&vfs, m.str(0), png);
  }
  if (!ok) {
    mj_deleteVFS(&vfs);
    throw InputError(source + ": could not stage the model in MuJoCo's virtual file system");
  }
  std::array<char, 1024> error{};
  mjModel* model = mj_loadXML(name.c_str(), &vfs, error.data(), static_cast<int>(error.size()));
  mj_deleteVFS(&vfs);
  if (model == nullptr) throw InputError(source + ": MuJoCo could not load the model: " + error.data());
  mjData* data = mj_makeData(model);
  mj_forward(model, data);
  return {model, data};
}

}  // namespace

MjScene::MjScene(mjModel* m, mjData* d) : model_(m), data_(d) {
  rig_body_ = mj_name2id(m, mjOBJ_BODY, kRigBodyName);
  if (rig_body_ >= 0) rig_mocap_ = m->body_mocapid[rig_body_];
}

void MjScene::set_rig_pose(const Transform& T_world_body) {
  if (rig_mocap_ < 0) {
    throw InputError(std::string("MjScene: body \"") + kRigBodyName + "\" is missing or not a mocap body");
  }
  const Eigen::Quaterniond q(T_world_body.linear());
  for (int k = 0; k < 3; ++k) data_->mocap_pos[3 * rig_mocap_ + k] = T_world_body.translation()[k];
  data_->mocap_quat[4 * rig_mocap_ + 0] = q.w();
  data_->mocap_quat[4 * rig_mocap_ + 1] = q.x();
  data_->mocap_quat[4 * rig_mocap_ + 2] = q.y();
  data_->mocap_quat[4 * rig_mocap_ + 3] = q.z();
  mj_kinematics(model_.get(), data_.get());
}

Transform MjScene::rig_pose() const {
  if (rig_body_ < 0) throw InputError(std::string("MjScene: body \"") + kRigBodyName + "\" is missing");
  const mjtNum* p = data_->xpos + 3 * rig_body_;
  const mjtNum* q = data_->xquat + 4 * rig_body_;
  Transform T = Transform::Identity();
  T.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  T.translation() = Vec3(p[0], p[1], p[2]);
  return T;
}

std::unique_ptr<mjData, MjDataDeleter> MjScene::copy_data() const {
  return std::unique_ptr<mjData, MjDataDeleter>(mj_copyData(nullptr, model_.get(), data_.get()));
}

MjScene MjScene::from_file(const std::string& mjcf_path) {
  return load(read_text_file(mjcf_path), "scene.xml", mjcf_path);
}

MjScene MjScene::from_string(const std::string& mjcf, const std::string& name) {
  return load(mjcf, name, name);
}

double MjScene::cast_ray(const mjData* data, const Vec3& from, const Vec3& dir, int* geom) const {
  const mjtNum pnt[3] = {from.x(), from.y(), from.z()};
  const mjtNum vec[3] = {dir.x(), dir.y(), dir.z()};
  mjtByte groups[mjNGROUP];
  for (int g = 0; g < mjNGROUP; ++g) groups[g] = g == kRigGeomGroup ? 0 : 1;
  int hit = -1;
  const double d = mj_ray(model_.get(), data, pnt, vec, groups, 1, -1, &hit);
  if (geom) *geom = hit;
  return d;
}

}  // namespace sb::sim
